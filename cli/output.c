/* Atomic output files (see output.h). */
#define _POSIX_C_SOURCE 200809L
#include "output.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

int cli_output_open(cli_output *out, const char *path)
{
    memset(out, 0, sizeof *out);
    if (!path || strcmp(path, "-") == 0) {
        out->fp = stdout;
        out->is_stdout = 1;
        snprintf(out->path, sizeof out->path, "-");
        return 0;
    }
    if (strlen(path) + 16 >= sizeof out->path)
        return cli_fail(CLI_EXIT_IO, "output path too long: %.60s...", path);
    snprintf(out->path, sizeof out->path, "%s", path);
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode))
            return cli_fail(CLI_EXIT_IO, "cannot write %s: it is a directory", path);
        /* A device or a pipe: written in place, never replaced. */
        out->fp = fopen(path, "w");
        if (!out->fp)
            return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", path, strerror(errno));
        return 0;
    }
    snprintf(out->tmp_path, sizeof out->tmp_path, "%s.tmp-XXXXXX", path);
    int fd = mkstemp(out->tmp_path);
    if (fd < 0) {
        int e = errno;
        out->tmp_path[0] = '\0';
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", path, strerror(e));
    }
    out->fp = fdopen(fd, "w");
    if (!out->fp) {
        int e = errno;
        close(fd);
        unlink(out->tmp_path);
        out->tmp_path[0] = '\0';
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", path, strerror(e));
    }
    /* mkstemp makes 0600; give the file the usual mode under the umask. */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    return 0;
}

int cli_output_commit(cli_output *out)
{
    if (!out->fp)
        return CLI_EXIT_IO;
    int failed = fflush(out->fp) != 0 || ferror(out->fp);
    int e = errno;
    if (out->is_stdout) {
        out->fp = NULL;
        if (failed)
            return cli_fail(CLI_EXIT_IO, "cannot write to standard output: %s", strerror(e));
        return 0;
    }
    if (fclose(out->fp) != 0 && !failed) {
        failed = 1;
        e = errno;
    }
    out->fp = NULL;
    if (failed) {
        if (out->tmp_path[0])
            unlink(out->tmp_path);
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", out->path, strerror(e));
    }
    if (out->tmp_path[0] && rename(out->tmp_path, out->path) != 0) {
        e = errno;
        unlink(out->tmp_path);
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", out->path, strerror(e));
    }
    return 0;
}

void cli_output_abort(cli_output *out)
{
    if (out->fp && !out->is_stdout)
        fclose(out->fp);
    out->fp = NULL;
    if (out->tmp_path[0])
        unlink(out->tmp_path);
    out->tmp_path[0] = '\0';
}
