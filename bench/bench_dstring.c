/*
 * bench_dstring: the distributed string (issue 11) against its targets, in
 * one run, one core. A 3000 m string in a deviated well (vertical to
 * 1500 m, built to 60 degrees by 2100 m, held to the bit; 5 1/2 in pipe
 * with 230 m of 8 in collars; mud 1200 kg/m^3; contact mu 0.4 / 0.25; bit
 * off bottom; soft PI drive at 30 rpm) from rest for 20 s of simulated time,
 * samples every 10 ms counted but not written, at cells of 1 m and 10 m.
 * Reported: CPU seconds (median of 5; of 3 at 1 m), the real-time factor
 * (simulated over CPU time; targets 30 at 1 m and 1000 at 10 m), the cost
 * per node and step, and the memory a node costs: the growth of the peak
 * resident set of a child that builds and runs the string from 1 m to
 * 0.1 m cells (target: O(cells), at most 512 bytes a node). A
 * benchmark, not a test: it exits 0 whether or not targets are met.
 */
#define _DEFAULT_SOURCE /* wait4 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_timing.h"
#include "stickslip.h"

static const char well[] = "[string]\nmodel = distributed\n"
                           "[section.1]\nlength = 2770\nod = 0.1397\nid = 0.1214\n"
                           "[section.2]\nlength = 230\nod = 0.2032\nid = 0.0714\n"
                           "[mud]\ndensity = 1200\n[contact]\nmu_s = 0.4\nmu_k = 0.25\n"
                           "[survey.1]\nmd = 0\ninc = 0\n[survey.2]\nmd = 1500\ninc = 0\n"
                           "[survey.3]\nmd = 2100\ninc = 60\n[survey.4]\nmd = 3000\ninc = 60\n"
                           "[bit]\non_bottom = false\n[drive]\nmode = pi\nrpm = 30\ninertia = 2900\n";

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int count(void *user, const ss_chain_sample *s)
{
    (void)s;
    ++*(long *)user;
    return 0;
}

/* The bench's config at this cell length (INI lines set one by one). */
static ss_config *config_at(double cell)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    char section[32] = "", line[128];
    const char *p = well;
    while (*p) {
        size_t len = strcspn(p, "\n");
        snprintf(line, sizeof line, "%.*s", (int)len, p);
        p += len + (p[len] == '\n');
        if (line[0] == '[') {
            snprintf(section, sizeof section, "%.*s", (int)(strlen(line) - 2), line + 1);
            continue;
        }
        char *eq = strchr(line, '=');
        *eq = '\0';
        char key[96];
        snprintf(key, sizeof key, "%s.%.*s", section, (int)strcspn(line, " "), line);
        if (ss_config_set(cfg, key, eq + 2, &err)) {
            fprintf(stderr, "bench_dstring: %s\n", err.message);
            exit(1);
        }
    }
    ss_config_set_number(cfg, "string.cell_length", cell, &err);
    return cfg;
}

typedef struct result {
    double cpu, simulated, per_node_step;
    size_t nodes;
} result;

static result run_once(double cell, double duration)
{
    ss_config *cfg = config_at(cell);
    ss_dstring *s = NULL;
    ss_error err;
    if (ss_config_dstring(cfg, 0, 0.0, &s, &err)) {
        fprintf(stderr, "bench_dstring: %s\n", err.message);
        exit(1);
    }
    long rows = 0;
    long every = (long)(0.01 / s->step + 0.5);
    ss_dstring_options o = {duration, every > 0 ? every : 1};
    double t0 = cpu_s();
    /* as simulate and cycle run it: no energy summary */
    if (ss_dstring_run(s, &o, count, &rows, NULL, NULL, NULL, &err)) {
        fprintf(stderr, "bench_dstring: %s\n", err.message);
        exit(1);
    }
    double steps = floor(duration / s->step * (1.0 + 1e-12));
    result r = {cpu_s() - t0, steps * s->step, 0.0, s->nodes};
    r.per_node_step = r.cpu / (steps * (double)s->nodes);
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    return r;
}

/* Peak resident memory (kB) of a child that builds and runs the string
 * for one simulated second. */
static long child_peak_kb(double cell)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        run_once(cell, 1.0);
        _exit(0);
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_dstring: the memory child failed\n");
        exit(1);
    }
    return ru.ru_maxrss;
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    printf("stickslip bench_dstring: 3000 m deviated well off bottom, soft PI drive, 20 s from rest, one core\n\n");
    printf("%-34s %-12s %-16s %-14s %8s  %s\n", "measure", "nodes", "figure", "target", "ratio", "met");
    const double cells[2] = {1.0, 10.0}, targets[2] = {30.0, 1000.0};
    const int reps[2] = {3, 5};
    long base_kb = child_peak_kb(1000.0); /* the process itself, nearly no string */
    for (int c = 0; c < 2; c++) {
        double cpu[5], per[5];
        result r = {0};
        for (int k = 0; k < reps[c]; k++) {
            r = run_once(cells[c], 20.0);
            cpu[k] = r.cpu;
            per[k] = r.per_node_step;
        }
        double t = median(cpu, (size_t)reps[c]), factor = r.simulated / t;
        char what[64], fig[32], tgt[32];
        snprintf(what, sizeof what, "real-time factor, %g m cells", cells[c]);
        snprintf(fig, sizeof fig, "%.0f x (%.3f s)", factor, t);
        snprintf(tgt, sizeof tgt, ">= %.0f x", targets[c]);
        printf("%-34s %-12zu %-16s %-14s %8.2f  %s\n", what, r.nodes, fig, tgt, targets[c] / factor,
               factor >= targets[c] ? "yes" : "NO");
        snprintf(what, sizeof what, "  per node and step, %g m cells", cells[c]);
        snprintf(fig, sizeof fig, "%.2f ns", median(per, (size_t)reps[c]) * 1e9);
        printf("%-34s %-12s %-16s\n", what, "", fig);
    }
    /* memory: the growth from 1 m to 0.1 m cells (27 000 more nodes) */
    long kb1 = child_peak_kb(1.0), kb01 = child_peak_kb(0.1);
    double per_node = (double)(kb01 - kb1) * 1024.0 / 27000.0;
    char fig[32];
    snprintf(fig, sizeof fig, "%.0f B a node", per_node);
    printf("%-34s %-12s %-16s %-14s %8.2f  %s\n", "memory per node (0.1 m vs 1 m)", "30001", fig, "<= 512 B",
           per_node / 512.0, per_node <= 512.0 ? "yes" : "NO");
    printf("  peak %ld kB at 1 m cells, %ld kB at 0.1 m, %ld kB with one cell of 1000 m\n", kb1, kb01, base_kb);
    printf("\n(ratio: target / figure; CPU time of this process; the machine may be shared)\n");
    return 0;
}
