/*
 * The resumable output of sweep and ensemble (checkpoint.h): PATH.partial
 * written and flushed block by block, checked and cut back to its last
 * whole, expected row on --resume, renamed to PATH at the end.
 */
#define _POSIX_C_SOURCE 200809L /* ftruncate, fileno */
#include "checkpoint.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

/* Reads PATH.partial back: the header, then whole rows while fn accepts
 * them; the file is cut after the last accepted row. */
static int resume(cli_checkpoint *c, const char *header, long max_rows, cli_checkpoint_row_fn fn, void *user)
{
    FILE *fp = fopen(c->partial, "r+");
    if (!fp)
        return -1; /* nothing to resume: a fresh start */
    size_t cap = 1 << 16, len;
    char *line = malloc(cap);
    if (!line) {
        fclose(fp);
        return cli_fail(CLI_EXIT_IO, "out of memory");
    }
    long keep = 0; /* bytes of the file kept */
    long rows = -1; /* -1: the header not read yet */
    int st = 0;
    while (fgets(line, (int)cap, fp)) {
        len = strlen(line);
        if (len == 0 || line[len - 1] != '\n')
            break; /* a torn last line (or one too long): dropped */
        line[len - 1] = '\0';
        if (rows < 0) {
            if (strcmp(line, header) != 0) {
                st = cli_fail(CLI_EXIT_INPUT, "--resume: %s has another header ('%.60s'), not this run's: "
                              "remove it to start again", c->partial, line);
                break;
            }
        } else if (rows >= max_rows || !fn(user, rows, line)) {
            st = cli_fail(CLI_EXIT_INPUT, "--resume: row %ld of %s is not this run's row %ld (another sweep?): "
                          "remove it to start again", rows + 1, c->partial, rows + 1);
            break;
        }
        rows++;
        keep += (long)len;
    }
    free(line);
    if (!st && rows < 0) {
        /* not even a header: start again */
        fclose(fp);
        return -1;
    }
    if (!st && (fflush(fp) || ftruncate(fileno(fp), keep) || fseek(fp, keep, SEEK_SET)))
        st = cli_fail(CLI_EXIT_IO, "--resume: cannot cut %s back to its whole rows: %s", c->partial, strerror(errno));
    if (st) {
        fclose(fp);
        return st;
    }
    c->fp = fp;
    c->rows = rows;
    return 0;
}

int cli_checkpoint_open(cli_checkpoint *c, const char *path, const char *header, int resume_run, long max_rows,
                        cli_checkpoint_row_fn fn, void *user, int *done)
{
    memset(c, 0, sizeof *c);
    *done = 0;
    if (!path || strcmp(path, "-") == 0) {
        if (resume_run)
            return cli_fail(CLI_EXIT_INPUT, "--resume needs -o FILE (a run to standard output has no checkpoint)");
        c->fp = stdout;
        c->is_stdout = 1;
        fprintf(stdout, "%s\n", header);
        return 0;
    }
    if (strlen(path) + 10 >= sizeof c->path)
        return cli_fail(CLI_EXIT_IO, "output path too long: %.60s...", path);
    snprintf(c->path, sizeof c->path, "%s", path);
    snprintf(c->partial, sizeof c->partial, "%s.partial", path);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return cli_fail(CLI_EXIT_IO, "cannot write %s: it is a directory", path);
    if (resume_run) {
        int r = resume(c, header, max_rows, fn, user);
        if (r >= 0)
            return r;
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            *done = 1; /* finished before: nothing to do */
            return 0;
        }
    }
    c->fp = fopen(c->partial, "w");
    if (!c->fp)
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", c->partial, strerror(errno));
    if (fprintf(c->fp, "%s\n", header) < 0 || fflush(c->fp)) {
        int e = errno;
        fclose(c->fp);
        c->fp = NULL;
        remove(c->partial);
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", c->partial, strerror(e));
    }
    return 0;
}

int cli_checkpoint_write(cli_checkpoint *c, const char *text, size_t len)
{
    if (fwrite(text, 1, len, c->fp) != len || fflush(c->fp))
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", c->is_stdout ? "standard output" : c->partial,
                        strerror(errno));
    return 0;
}

int cli_checkpoint_commit(cli_checkpoint *c)
{
    if (c->is_stdout)
        return fflush(stdout) ? cli_fail(CLI_EXIT_IO, "cannot write standard output: %s", strerror(errno)) : 0;
    int failed = fflush(c->fp) || fsync(fileno(c->fp));
    failed |= fclose(c->fp) != 0;
    c->fp = NULL;
    if (failed)
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s (kept for --resume)", c->partial, strerror(errno));
    if (rename(c->partial, c->path))
        return cli_fail(CLI_EXIT_IO, "cannot rename %s to %s: %s", c->partial, c->path, strerror(errno));
    return 0;
}

void cli_checkpoint_close(cli_checkpoint *c)
{
    if (c->fp && !c->is_stdout)
        fclose(c->fp);
    c->fp = NULL;
}
