/* Atomic output files (see output.h). */
#define _POSIX_C_SOURCE 200809L
#include "output.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

/* The temporary file being written, removed if the program is interrupted
 * (SIGINT, SIGTERM, SIGHUP, SIGPIPE) so that no partial file is left. One at
 * a time: the program writes its outputs one after another. */
static char pending_tmp[4096];
static volatile sig_atomic_t pending_set = 0;

static void on_signal(int sig)
{
    if (pending_set)
        unlink(pending_tmp);
    signal(sig, SIG_DFL);
    raise(sig);
}

static void track_tmp(const char *path)
{
    static int installed = 0;
    if (!installed) {
        int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
        for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
            struct sigaction sa;
            memset(&sa, 0, sizeof sa);
            sa.sa_handler = on_signal;
            sigemptyset(&sa.sa_mask);
            sigaction(sigs[i], &sa, NULL);
        }
        installed = 1;
    }
    pending_set = 0;
    if (path) {
        snprintf(pending_tmp, sizeof pending_tmp, "%s", path);
        pending_set = 1;
    }
}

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
    track_tmp(out->tmp_path);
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
        track_tmp(NULL);
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", out->path, strerror(e));
    }
    if (out->tmp_path[0] && rename(out->tmp_path, out->path) != 0) {
        e = errno;
        unlink(out->tmp_path);
        track_tmp(NULL);
        return cli_fail(CLI_EXIT_IO, "cannot write %s: %s", out->path, strerror(e));
    }
    track_tmp(NULL);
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
    track_tmp(NULL);
}
