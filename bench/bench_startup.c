/*
 * Process start of the program (issue 10 §2): how long `stickslip --version`,
 * `params`, `cycle` and `critical` (the pendulum's commands), a small lumped
 * string and a figure take from spawn to exit, beside the floor - an empty C
 * program linked with libc alone (startup_floor, built beside this one) -
 * each as milliseconds per run and as a ratio to the floor.
 *
 * usage: bench_startup STICKSLIP [RUNS]     (RUNS per command, default 200)
 *
 * Each command runs RUNS times, spawned directly (posix_spawn, no shell),
 * output to /dev/null, in ROUNDS rounds that interleave the commands (so a
 * busy spell of a shared machine falls on all of them), each run timed on
 * its own: the median and the minimum per run, the children's user + system
 * CPU time per run, and the median's and the minimum's ratios to the
 * floor's. The heavy rows
 * (the lumped run, the figure) run a tenth as often.
 */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_timing.h"

extern char **environ;

#define ROUNDS 5
#define MAX_ARGS 16

typedef struct row {
    const char *label;
    const char *argv[MAX_ARGS]; /* argv[0] is filled in: the program */
    int heavy;                  /* a tenth of the runs */
    double *ms;                 /* every run's wall time */
    int n;                      /* runs so far */
    double cpu;                 /* s, all runs */
} row;

static double children_cpu_s(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)ru.ru_utime.tv_sec + (double)ru.ru_stime.tv_sec +
           1e-6 * ((double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_usec);
}

/* Runs argv n times, the wall time of each into ms[]; the children's CPU
 * time is added to *cpu. 0, or -1 (reported) when a run fails. */
static int run_n(char *const *argv, int n, const posix_spawn_file_actions_t *fa, double *ms, double *cpu)
{
    double c0 = children_cpu_s();
    for (int i = 0; i < n; i++) {
        pid_t pid;
        int st;
        double t0 = now_s();
        if (posix_spawn(&pid, argv[0], fa, NULL, argv, environ) != 0) {
            fprintf(stderr, "bench_startup: cannot run %s\n", argv[0]);
            return -1;
        }
        if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            fprintf(stderr, "bench_startup: %s %s failed (status %d)\n", argv[0], argv[1] ? argv[1] : "", st);
            return -1;
        }
        ms[i] = 1e3 * (now_s() - t0);
    }
    *cpu += children_cpu_s() - c0;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: bench_startup STICKSLIP [RUNS]\n");
        return 2;
    }
    const char *prog = argv[1];
    int runs = argc == 3 ? atoi(argv[2]) : 200;
    if (runs < ROUNDS * 10)
        runs = ROUNDS * 10;
    /* the floor: startup_floor beside this program */
    static char floor_path[4200];
    snprintf(floor_path, sizeof floor_path, "%s", argv[0]);
    char *slash = strrchr(floor_path, '/');
    snprintf(slash ? slash + 1 : floor_path, sizeof floor_path - (size_t)(slash ? slash + 1 - floor_path : 0),
             "startup_floor");
    static char tmpdir[4096], figure[4200];
    const char *t = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/bench-startup-XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(tmpdir)) {
        fprintf(stderr, "bench_startup: no temporary folder\n");
        return 1;
    }
    snprintf(figure, sizeof figure, "%s/phase.svg", tmpdir);

    row rows[] = {
        {"floor: empty C program (libc)", {NULL}, 0, NULL, 0, 0},
        {"stickslip --version", {NULL, "--version"}, 0, NULL, 0, 0},
        {"stickslip params", {NULL, "params"}, 0, NULL, 0, 0},
        {"stickslip cycle", {NULL, "cycle"}, 0, NULL, 0, 0},
        {"stickslip critical", {NULL, "critical"}, 0, NULL, 0, 0},
        {"stickslip cycle --model lumped --elements 2 --duration 1", {NULL, "cycle", "--model", "lumped", "--elements", "2", "--duration", "1"}, 1, NULL, 0, 0},
        {"stickslip plot --what phase -o F.svg (draws)", {NULL, "plot", "--what", "phase", "-o", figure}, 1, NULL, 0, 0},
    };
    size_t n_rows = sizeof rows / sizeof rows[0];
    rows[0].argv[0] = floor_path;
    for (size_t r = 1; r < n_rows; r++)
        rows[r].argv[0] = prog;
    for (size_t r = 0; r < n_rows; r++)
        if (!(rows[r].ms = malloc((size_t)runs * sizeof *rows[r].ms))) {
            fprintf(stderr, "bench_startup: out of memory\n");
            return 1;
        }

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    int failed = 0;
    for (int round = 0; round < ROUNDS && !failed; round++)
        for (size_t r = 0; r < n_rows && !failed; r++) {
            int n = runs / ROUNDS / (rows[r].heavy ? 10 : 1);
            failed = run_n((char *const *)rows[r].argv, n, &fa, rows[r].ms + rows[r].n, &rows[r].cpu) != 0;
            rows[r].n += n;
        }
    posix_spawn_file_actions_destroy(&fa);
    unlink(figure);
    rmdir(tmpdir);
    if (failed)
        return 1;
    printf("process start, ms per run: %d runs per command (a tenth for the last two) in %d interleaved rounds\n",
           runs, ROUNDS);
    printf("  %-58s %8s %8s %8s %8s %8s\n", "command", "median", "min", "cpu", "x floor", "(min)");
    double floor_ms = 0.0, floor_min = 0.0;
    for (size_t r = 0; r < n_rows; r++) {
        double med = median(rows[r].ms, (size_t)rows[r].n); /* sorts: ms[0] is the minimum */
        if (r == 0) {
            floor_ms = med;
            floor_min = rows[r].ms[0];
        }
        printf("  %-58s %8.2f %8.2f %8.2f %8.2f %8.2f\n", rows[r].label, med, rows[r].ms[0],
               1e3 * rows[r].cpu / rows[r].n, med / floor_ms, rows[r].ms[0] / floor_min);
        free(rows[r].ms);
    }
    return 0;
}
