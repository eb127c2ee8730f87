/*
 * bench_map: the pendulum map and the time history against their floors
 * (issue 10 section 2), in one run, single thread. In process, over the
 * cells of the map mu_S 0.5..1 x 20..200 rpm (paper's case, paper damping):
 *   1. ss_cycle_analyse per cell beside the minimal closed-form cell: the
 *      fewest libm calls that classify a cell and give its period (the first
 *      trough of the bit speed in closed form; if it reaches zero, Newton on
 *      the slip's end, then the stick time T_S - H over K phi), with its
 *      mean libm calls per cell (sqrt counted, sin and cos of one argument
 *      as one sincos) and its agreement with ss_cycle_analyse;
 *   2. the cost per cell of setting the two keys and resolving the config
 *      beside patching the resolved parameters (ss_params_patch).
 * Then the CLI itself as a child process (OMP_NUM_THREADS=1) writing to a
 * temporary file, with the child's peak memory (getrusage):
 *   3. map 1000 x 1000 cells per cell    (target <= 0.4 us)
 *   4. map 1e6 x 2 cells per cell, and its memory beside the 1000 x 1000's
 *      (targets: the same per-cell cost, memory that does not grow with the
 *      row: <= 2 x that of the 1000 x 1000 map)
 *   5. simulate --dt 1e-4 --duration 600, rows per second (target >= 1e7),
 *      to a file, and beside it the floor of that: the same bytes written
 *      by a child that does nothing else, to a fresh file in the same
 *      folder, in the same 64 KiB blocks (the kernel's cost of a new file's
 *      pages alone varies several-fold on a virtual machine, so the two
 *      alternate), and the program's own work with its rows sent to
 *      /dev/null.
 * Figures are medians of repetitions, in CPU time (the machine may be
 * shared; the child's user + sys time, so its writes count, with its wall
 * time beside), each printed beside its target as a ratio. A benchmark, not a
 * test: it exits 0 whether or not targets are met. Run by `make bench`;
 * `bench_map PROGRAM` runs another build's stickslip as the child.
 */
#define _DEFAULT_SOURCE /* wait4 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_timing.h"
#include "stickslip.h"

#ifndef STICKSLIP_CLI
#define STICKSLIP_CLI "./stickslip"
#endif

#define REPS 5
#define GRID_X 200 /* cells of the in-process figures: mu_S */
#define GRID_Y 200 /*                                   rpm */
#define CLI_REPS 3

static volatile double sink;

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const ss_error *err)
{
    fprintf(stderr, "bench_map: %s: %s\n", what, err->message);
    exit(1);
}

/* ---- the minimal closed-form cell (paper damping: no c phi terms) ---- */

static long libm_calls; /* counted in a separate, untimed pass */
#define CALLS(n) (counting ? (void)(libm_calls += (n)) : (void)0)

typedef struct floor_cell {
    int stick_slip;
    double period;
} floor_cell;

/* From the breakaway x0 = -T_S/K, x' = -phi, the slip is y = x + T_K/K =
 * e^{-s t} (p cos w t + q sin w t); the bit speed is phi + y'. Underdamped
 * cells only (the map's are). */
static floor_cell minimal_cell(const ss_system *sys, int counting)
{
    floor_cell out = {0, NAN};
    double J = sys->inertia, K = sys->stiffness, phi = sys->table_speed;
    double s = sys->damping / (2.0 * J), wn = sqrt(K / J), w = sqrt((wn - s) * (wn + s));
    CALLS(2); /* sqrt, sqrt */
    double p = (sys->kinetic_torque - sys->static_torque) / K, q = (-phi + s * p) / w;
    /* y' = e^{-s t} (a cos + b sin), y'' = e^{-s t} (c cos + d sin) */
    double a = -s * p + w * q, b = -s * q - w * p;
    double c = -s * a + w * b, d = -s * b - w * a;
    /* y'' = 0 at w t = th + k pi: the first positive root is the peak of
     * the bit speed (it starts at 0 and rises), the next the first trough,
     * where sin and cos change sign and the decay is e^{-s pi / w} more */
    double th = atan(-c / d);
    if (th <= 0.0)
        th += 3.14159265358979323846;
    double tp = th / w, ep = exp(-s * tp), ct = cos(th), st = sin(th), decay = exp(-s * 3.14159265358979323846 / w);
    CALLS(4); /* atan, exp, sincos (one call: the compiler pairs them), exp */
    double dv = ep * (a * ct + b * st); /* y' at the peak */
    double vpeak = phi + dv, vmin = phi - dv * decay;
    if (vmin > 0.0)
        return out; /* later troughs are shallower: steady sliding */
    /* the slip's end: v = 0 between the peak and the trough, where v is
     * monotonic; first guess by inverting half a cosine, then Newton */
    double te = tp + 3.14159265358979323846 / w, r = vpeak / (vpeak - vmin);
    double t = tp + (te - tp) * acos(1.0 - 2.0 * r) / 3.14159265358979323846;
    CALLS(1);
    double y = 0.0;
    for (int it = 0; it < 20; it++) {
        double wt = w * t, e = exp(-s * t), cw = cos(wt), sw = sin(wt);
        CALLS(2); /* exp, sincos */
        double v = phi + e * (a * cw + b * sw), v1 = e * (c * cw + d * sw);
        y = e * (p * cw + q * sw);
        double step = v / v1;
        t -= step;
        if (fabs(step) <= 1e-15 * t)
            break;
    }
    double x1 = y - sys->kinetic_torque / K; /* at the last iterate (within its step) */
    double stick = (sys->static_torque + K * x1) / (K * phi); /* (T_S - H) / (K phi), H = -K x */
    out.stick_slip = 1;
    out.period = t + fmax(stick, 0.0);
    return out;
}

/* ---- the grid ---- */

typedef struct grid {
    ss_system sys[GRID_X * GRID_Y];
    double mu[GRID_X], rpm[GRID_Y];
} grid;

static void make_grid(grid *g, ss_config *paper)
{
    ss_error err;
    for (int i = 0; i < GRID_X; i++)
        g->mu[i] = 0.5 + 0.5 * i / (GRID_X - 1.0);
    for (int j = 0; j < GRID_Y; j++)
        g->rpm[j] = 20.0 + 180.0 * j / (GRID_Y - 1.0);
    for (int j = 0; j < GRID_Y; j++)
        for (int i = 0; i < GRID_X; i++) {
            ss_params p;
            if (ss_config_set_number(paper, "friction.mu_s", g->mu[i], &err) ||
                ss_config_set_number(paper, "drive.rpm", g->rpm[j], &err) || ss_config_resolve(paper, &p, &err))
                die("grid cell", &err);
            g->sys[j * GRID_X + i] = ss_params_system(&p, 0);
        }
}

static double time_analyse(const grid *g)
{
    ss_error err;
    double acc = 0.0, t0 = cpu_s();
    for (int k = 0; k < GRID_X * GRID_Y; k++) {
        ss_cycle cy;
        if (ss_cycle_analyse(&g->sys[k], 0, &cy, &err))
            die("ss_cycle_analyse", &err);
        acc += cy.stick_slip ? cy.period : 0.0;
    }
    double t = cpu_s() - t0;
    sink += acc;
    return t / (GRID_X * GRID_Y);
}

static double time_floor(const grid *g)
{
    double acc = 0.0, t0 = cpu_s();
    for (int k = 0; k < GRID_X * GRID_Y; k++) {
        floor_cell f = minimal_cell(&g->sys[k], 0);
        acc += f.stick_slip ? f.period : 0.0;
    }
    double t = cpu_s() - t0;
    sink += acc;
    return t / (GRID_X * GRID_Y);
}

/* Setting the two keys and resolving, per cell. */
static double time_resolve(ss_config *cfg, const grid *g)
{
    ss_error err;
    double acc = 0.0, t0 = cpu_s();
    for (int j = 0; j < GRID_Y; j++)
        for (int i = 0; i < GRID_X; i++) {
            ss_params p;
            if (ss_config_set_number(cfg, "friction.mu_s", g->mu[i], &err) ||
                ss_config_set_number(cfg, "drive.rpm", g->rpm[j], &err) || ss_config_resolve(cfg, &p, &err))
                die("resolve", &err);
            acc += p.static_torque[0] + p.table_speed;
        }
    double t = cpu_s() - t0;
    sink += acc;
    return t / (GRID_X * GRID_Y);
}

static double time_patch(const ss_params *base, const grid *g)
{
    ss_params p = *base;
    int cx = ss_params_patch_find(&p, "friction.mu_s"), cy = ss_params_patch_find(&p, "drive.rpm");
    double acc = 0.0, t0 = cpu_s();
    for (int j = 0; j < GRID_Y; j++)
        for (int i = 0; i < GRID_X; i++) {
            if (ss_params_patch(&p, cx, g->mu[i]) || ss_params_patch(&p, cy, g->rpm[j])) {
                fprintf(stderr, "bench_map: patch refused\n");
                exit(1);
            }
            acc += p.static_torque[0] + p.table_speed;
        }
    double t = cpu_s() - t0;
    sink += acc;
    return t / (GRID_X * GRID_Y);
}

/* ---- the CLI as a child ---- */

typedef struct child_run {
    double wall, cpu; /* s */
    long maxrss_kb;
    long lines; /* of the output file, header included */
    long bytes; /* of the output file */
} child_run;

static pid_t fork_or_die(void)
{
    pid_t pid = fork();
    if (pid < 0) {
        perror("bench_map: fork");
        exit(1);
    }
    return pid;
}

/* Waits for child pid, which must exit 0; its wall time since t0, CPU time
 * (user + sys) and peak memory into r. */
static void wait_child(pid_t pid, double t0, const char *what, child_run *r)
{
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "bench_map: %s failed\n", what);
        exit(1);
    }
    r->wall = now_s() - t0;
    r->cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
             1e-6 * (double)ru.ru_stime.tv_usec;
    r->maxrss_kb = ru.ru_maxrss;
}

static child_run run_cli(char *const argv[], const char *out_path)
{
    child_run r = {0, 0, 0, 0, 0};
    double t0 = now_s();
    pid_t pid = fork_or_die();
    if (pid == 0) {
        setenv("OMP_NUM_THREADS", "1", 1);
        execv(argv[0], argv);
        fprintf(stderr, "bench_map: cannot run %s\n", argv[0]);
        _exit(127);
    }
    char what[160];
    snprintf(what, sizeof what, "%s %s", argv[0], argv[1]);
    wait_child(pid, t0, what, &r);
    FILE *f = fopen(out_path, "r");
    if (f) {
        char buf[1 << 16];
        size_t n;
        while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        {
            r.bytes += (long)n;
            for (size_t k = 0; k < n; k++)
                r.lines += buf[k] == '\n';
        }
        fclose(f);
    }
    if (strcmp(out_path, "/dev/null") != 0)
        unlink(out_path);
    return r;
}

/* The floor of writing a file: a child that writes `bytes` bytes to a new
 * file at out_path in 64 KiB blocks and does nothing else; its CPU time
 * (user + sys) and wall time. */
static child_run run_write_floor(long bytes, const char *out_path)
{
    child_run r = {0, 0, 0, 0, bytes};
    double t0 = now_s();
    pid_t pid = fork_or_die();
    if (pid == 0) {
        static char block[1 << 16];
        memset(block, '7', sizeof block);
        FILE *f = fopen(out_path, "w");
        if (!f)
            _exit(1);
        for (long left = bytes; left > 0; left -= (long)sizeof block) {
            size_t n = left < (long)sizeof block ? (size_t)left : sizeof block;
            if (fwrite(block, 1, n, f) != n)
                _exit(1);
        }
        _exit(fclose(f) == 0 ? 0 : 1);
    }
    wait_child(pid, t0, "writing the floor's file", &r);
    unlink(out_path);
    return r;
}

/* Median wall and CPU time of CLI_REPS runs; the largest peak memory. */
static child_run run_cli_median(char *const argv[], const char *out_path)
{
    double wall[CLI_REPS], cpu[CLI_REPS];
    child_run r = {0, 0, 0, 0, 0};
    for (int k = 0; k < CLI_REPS; k++) {
        child_run one = run_cli(argv, out_path);
        wall[k] = one.wall;
        cpu[k] = one.cpu;
        if (one.maxrss_kb > r.maxrss_kb)
            r.maxrss_kb = one.maxrss_kb;
        r.lines = one.lines;
        r.bytes = one.bytes;
    }
    r.wall = median(wall, CLI_REPS);
    r.cpu = median(cpu, CLI_REPS);
    return r;
}

/* met: 1 yes, 0 no, -1 no target (a ratio to a floor) */
static void row(const char *what, const char *figure, const char *target, double ratio, int met)
{
    printf("%-58s %-24s %-22s %8.2f  %s\n", what, figure, target, ratio, met > 0 ? "yes" : met == 0 ? "NO" : "-");
}

int main(int argc, char **argv)
{
    /* the program to run: this build's, or another given (to compare builds) */
    const char *cli = argc > 1 ? argv[1] : STICKSLIP_CLI;
    double t_start = now_s();
    ss_error err;
    ss_config *paper = ss_config_create();
    if (!paper || ss_config_load_paper(paper, &err))
        die("paper case", &err);
    static grid g;
    make_grid(&g, paper);

    /* agreement and libm calls of the floor (untimed) */
    long agree = 0, sticks = 0;
    double worst = 0.0;
    libm_calls = 0;
    for (int k = 0; k < GRID_X * GRID_Y; k++) {
        ss_cycle cy;
        if (ss_cycle_analyse(&g.sys[k], 0, &cy, &err))
            die("ss_cycle_analyse", &err);
        floor_cell f = minimal_cell(&g.sys[k], 1);
        sticks += cy.stick_slip;
        if (f.stick_slip == cy.stick_slip) {
            agree++;
            if (cy.stick_slip && cy.backward_slips == 0)
                worst = fmax(worst, fabs(f.period - cy.period) / cy.period);
        }
    }
    double calls_per_cell = (double)libm_calls / (GRID_X * GRID_Y);

    double va[REPS], vf[REPS], vr[REPS], vp[REPS];
    ss_config *cfg = ss_config_copy(paper);
    ss_params base;
    if (!cfg || ss_config_resolve(cfg, &base, &err))
        die("resolve", &err);
    for (int r = 0; r < REPS; r++) {
        va[r] = time_analyse(&g);
        vf[r] = time_floor(&g);
        vr[r] = time_resolve(cfg, &g);
        vp[r] = time_patch(&base, &g);
    }
    double t_analyse = median(va, REPS), t_floor = median(vf, REPS), t_resolve = median(vr, REPS),
           t_patch = median(vp, REPS);
    ss_config_free(&cfg);
    ss_config_free(&paper);

    char tmp[] = "/tmp/bench_map_XXXXXX";
    int fd = mkstemp(tmp);
    if (fd < 0) {
        perror("bench_map: mkstemp");
        return 1;
    }
    close(fd);
    char *map_square[] = {(char *)cli, "map", "--x", "friction.mu_s=0.5:1:1000", "--y", "drive.rpm=20:200:1000",
                          "--quiet", "-o", tmp, NULL};
    char *map_narrow[] = {(char *)cli, "map", "--x", "friction.mu_s=0.5:1:1000000", "--y", "drive.rpm=20:200:2",
                          "--quiet", "-o", tmp, NULL};
    char *simulate[] = {(char *)cli, "simulate", "--dt", "1e-4", "--duration", "600", "-o", tmp, NULL};
    char *simulate_null[] = {(char *)cli, "simulate", "--dt", "1e-4", "--duration", "600", "-o", "/dev/null", NULL};
    child_run sq = run_cli_median(map_square, tmp), na = run_cli_median(map_narrow, tmp);
    /* simulate to a file and the floor of writing its bytes, alternately */
    child_run si = run_cli(simulate, tmp), fl;
    double si_cpu[CLI_REPS], fl_cpu[CLI_REPS], si_wall[CLI_REPS];
    for (int k = 0; k < CLI_REPS; k++) {
        child_run one = run_cli(simulate, tmp);
        fl = run_write_floor(si.bytes, tmp);
        si_cpu[k] = one.cpu;
        si_wall[k] = one.wall;
        fl_cpu[k] = fl.cpu;
        if (one.maxrss_kb > si.maxrss_kb)
            si.maxrss_kb = one.maxrss_kb;
    }
    si.cpu = median(si_cpu, CLI_REPS);
    si.wall = median(si_wall, CLI_REPS);
    fl.cpu = median(fl_cpu, CLI_REPS);
    child_run sn = run_cli_median(simulate_null, "/dev/null");
    /* CPU time of the child (user + sys: the writes count) on a shared
     * machine; wall time beside it */
    double sq_cell = sq.cpu / 1e6, na_cell = na.cpu / 2e6, rows_s = (double)(si.lines - 1) / si.cpu;
    printf("stickslip bench_map: pendulum map cells (paper's case, mu_S 0.5..1 x 20..200 rpm) and the CLI, "
           "single thread\n");
    printf("in process: %d x %d cells, median of %d (CPU time); CLI: %s, OMP_NUM_THREADS=1, median of %d\n"
           "(CPU time of the child, user + sys; wall time in brackets)\n\n",
           GRID_X, GRID_Y, REPS, cli, CLI_REPS);
    printf("%-58s %-24s %-22s %8s  %s\n", "measure", "figure", "target (floor)", "ratio", "met");
    char fig[64], tgt[64], what[96];
    snprintf(fig, sizeof fig, "%.3f us/cell", t_analyse * 1e6);
    snprintf(tgt, sizeof tgt, "floor %.3f us/cell", t_floor * 1e6);
    row("ss_cycle_analyse vs the minimal closed-form cell", fig, tgt, t_analyse / t_floor, -1);
    snprintf(what, sizeof what, "  (floor: %.1f libm calls/cell; %ld/%d cells agree, %ld stick;", calls_per_cell,
             agree, GRID_X * GRID_Y, sticks);
    printf("%s period to %.1e)\n", what, worst);
    snprintf(fig, sizeof fig, "%.3f us/cell", t_resolve * 1e6);
    snprintf(tgt, sizeof tgt, "patch %.3f us/cell", t_patch * 1e6);
    row("keys set + ss_config_resolve vs ss_params_patch (map uses)", fig, tgt, t_resolve / t_patch, -1);
    snprintf(fig, sizeof fig, "%.3f us/cell (%.3f)", sq_cell * 1e6, sq.wall / 1e6 * 1e6);
    row("map 1000 x 1000 to CSV, whole CLI", fig, "<= 0.4 us/cell", sq_cell / 0.4e-6, sq_cell <= 0.4e-6);
    snprintf(fig, sizeof fig, "%.3f us/cell (%.3f)", na_cell * 1e6, na.wall / 2e6 * 1e6);
    snprintf(tgt, sizeof tgt, "%.3f us/cell (1000^2)", sq_cell * 1e6);
    row("map 1e6 x 2 to CSV, whole CLI: per cell", fig, tgt, na_cell / sq_cell, na_cell <= 1.15 * sq_cell);
    snprintf(fig, sizeof fig, "%.1f MB (1000^2: %.1f)", na.maxrss_kb / 1024.0, sq.maxrss_kb / 1024.0);
    row("map 1e6 x 2: peak memory", fig, "<= 2 x the 1000^2 map", (double)na.maxrss_kb / (double)sq.maxrss_kb,
        na.maxrss_kb <= 2 * sq.maxrss_kb);
    snprintf(fig, sizeof fig, "%.2f M rows/s (%.2f)", rows_s * 1e-6, (double)(si.lines - 1) / si.wall * 1e-6);
    snprintf(what, sizeof what, "simulate --dt 1e-4 --duration 600 to a file (%ld rows)", si.lines - 1);
    row(what, fig, ">= 10 M rows/s", 1e7 / rows_s, rows_s >= 1e7);
    double rows = (double)(si.lines - 1), floor_rows_s = rows / fl.cpu, null_rows_s = rows / sn.cpu;
    snprintf(what, sizeof what, "  floor: its %.0f MB written, nothing else (64 KiB blocks)", (double)si.bytes / 1e6);
    snprintf(fig, sizeof fig, "%.2f M rows/s", floor_rows_s * 1e-6);
    snprintf(tgt, sizeof tgt, "simulate %.2f M rows/s", rows_s * 1e-6);
    row(what, fig, tgt, si.cpu / fl.cpu, -1); /* simulate over its floor */
    snprintf(fig, sizeof fig, "%.2f M rows/s", null_rows_s * 1e-6);
    row("  simulate's own work: the same rows to /dev/null", fig, ">= 10 M rows/s", 1e7 / null_rows_s,
        null_rows_s >= 1e7);
    printf("\n(ratio: figure / target, or time over the floor; %.1f MB peak for simulate; checksum %.6g; %.1f s)\n",
           si.maxrss_kb / 1024.0, (double)sink, now_s() - t_start);
    return 0;
}
