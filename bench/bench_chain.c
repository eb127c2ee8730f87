/*
 * Benchmark of the lumped string. Issue 6: 60 s of the paper's string cut
 * into 100 elements, Coulomb bit (mu_S = 1.2: the soft drive cures
 * stick-slip below about 1.0), soft PI top drive (500 kg m^2), sampled every
 * 10 ms, by the exact modal path and by the CVODE path, separately (target
 * <= 0.5 s). Issue 10 section 2: what `stickslip cycle --model lumped` does
 * for one friction case (the paper's first, mu_S = 0.85, constant-speed
 * drive, 60 s, 1 ms samples, ss_config_chain_cycle) at 100 elements (target
 * <= 0.25 s), and the exact path at 1000 elements (solver.method = exact,
 * 1 s: the decomposition is the cost) for its peak memory (target: O(N^2)
 * with a small constant, taken as 256 MB, about 256 bytes per N^2). Each issue-10
 * case runs in a child process, so that its peak resident set (getrusage
 * maxrss) is its own; times are medians of 5 runs (1 at 1000 elements),
 * each printed beside its target as a ratio. `bench_chain --quick` leaves
 * the 1000-element run (about a minute) out.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime, fork */
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_timing.h"
#include "stickslip.h"

typedef struct counter {
    long rows;
    double last_speed;
} counter;

static int count(void *user, const ss_chain_sample *s)
{
    counter *c = user;
    c->rows++;
    c->last_speed = s->bit_speed;
    return 0;
}

static int run(const ss_chain *ch, int method, const char *name)
{
    ss_chain_options o = {method, 60.0, 0.01, 0.0, 0.0, 0};
    double times[5];
    ss_chain_summary sum;
    counter c = {0, 0.0};
    for (int r = 0; r < 5; r++) {
        ss_error err;
        c.rows = 0;
        double t0 = now_s();
        int st = ss_chain_run(ch, &o, count, &c, &sum, &err);
        times[r] = now_s() - t0;
        if (st) {
            fprintf(stderr, "bench_chain: %s: %s\n", name, err.message);
            return 1;
        }
    }
    printf("  %-6s %8.3f s  (%ld switches, %ld breakaways, %ld samples; target <= 0.5 s)\n", name, median(times, 5),
           sum.events, sum.breakaways, c.rows);
    return 0;
}

static int issue6(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "100"}, {"drive.mode", "pi"},
                                 {"drive.tuning", "soft"},   {"drive.inertia", "500"},    {"friction.mu_s", "1.2"}};
    int st = !cfg || ss_config_load_paper(cfg, &err);
    for (size_t i = 0; !st && i < sizeof kv / sizeof kv[0]; i++)
        st = ss_config_set(cfg, kv[i][0], kv[i][1], &err);
    ss_chain *ch = NULL;
    if (!st)
        st = ss_config_chain(cfg, 0, &ch, &err);
    if (st) {
        fprintf(stderr, "bench_chain: %s\n", cfg ? err.message : "out of memory");
        ss_config_free(&cfg);
        return 1;
    }
    printf("Issue 6: 60 s of a 100-element string (paper's pipe and collars), Coulomb bit, soft PI drive, "
           "dt 10 ms:\n");
    st = run(ch, SS_METHOD_EXACT, "exact") | run(ch, SS_METHOD_CVODE, "cvode");
    ss_chain_free(&ch);
    ss_config_free(&cfg);
    return st;
}

/* What a child reports back. */
typedef struct measured {
    int status;      /* 0, or 1 with message */
    double seconds;  /* median time of one cycle */
    long maxrss_kb;  /* peak resident set of the child */
    int stick_slip;  /* the cycle's verdict, for the record */
    double period;
    char message[sizeof ((ss_error *)0)->message];
} measured;

/* In the child: the paper's case with kv set, ss_config_chain_cycle of the
 * first friction case repeats times. */
static void cycle_case(const char *const (*kv)[2], size_t nkv, int repeats, measured *m)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    int st = !cfg || ss_config_load_paper(cfg, &err);
    for (size_t i = 0; !st && i < nkv; i++)
        st = ss_config_set(cfg, kv[i][0], kv[i][1], &err);
    double times[5];
    ss_chain_cycle cy;
    for (int r = 0; !st && r < repeats; r++) {
        double t0 = now_s();
        st = ss_config_chain_cycle(cfg, 0, &cy, &err);
        times[r] = now_s() - t0;
    }
    if (st) {
        m->status = 1;
        snprintf(m->message, sizeof m->message, "%s", cfg ? err.message : "out of memory");
    } else {
        m->seconds = median(times, (size_t)repeats);
        m->stick_slip = cy.stick_slip;
        m->period = cy.period;
    }
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    m->maxrss_kb = ru.ru_maxrss;
    ss_config_free(&cfg);
}

static int in_child(const char *const (*kv)[2], size_t nkv, int repeats, measured *m)
{
    int fd[2];
    memset(m, 0, sizeof *m);
    if (pipe(fd))
        return 1;
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0)
        return 1;
    if (pid == 0) {
        close(fd[0]);
        measured r;
        memset(&r, 0, sizeof r);
        cycle_case(kv, nkv, repeats, &r);
        ssize_t w = write(fd[1], &r, sizeof r);
        _exit(w == (ssize_t)sizeof r ? 0 : 1);
    }
    close(fd[1]);
    ssize_t got = read(fd[0], m, sizeof *m);
    close(fd[0]);
    int ws = 0;
    waitpid(pid, &ws, 0);
    return got != (ssize_t)sizeof *m || !WIFEXITED(ws) || WEXITSTATUS(ws) != 0;
}

static int issue10(int quick)
{
    static const char *const kv100[][2] = {
        {"string.model", "lumped"}, {"string.elements", "100"}, {"run.duration", "60"}};
    static const char *const kv1000[][2] = {{"string.model", "lumped"},
                                            {"string.elements", "1000"},
                                            {"solver.method", "exact"},
                                            {"run.duration", "1"},
                                            {"run.settle", "0.5"}};
    measured m;
    int st = 0;
    printf("Issue 10 section 2, one friction case of `stickslip cycle --model lumped` (paper's string, mu_S = 0.85,\n"
           "constant-speed drive, 1 ms samples), each in a child process:\n");
    if (in_child(kv100, sizeof kv100 / sizeof kv100[0], 5, &m) || m.status) {
        fprintf(stderr, "bench_chain: 100 elements: %s\n", m.status ? m.message : "child failed");
        st = 1;
    } else {
        printf("  100 elements, 60 s, auto:    %6.3f s (target <= 0.25 s: %.2f of it), peak %6.1f MB; %s, period %.4f s\n",
               m.seconds, m.seconds / 0.25, m.maxrss_kb / 1000.0, m.stick_slip ? "stick-slip" : "no stick-slip",
               m.period);
    }
    if (quick) {
        printf("  1000 elements: left out (--quick)\n");
        return st;
    }
    if (in_child(kv1000, sizeof kv1000 / sizeof kv1000[0], 1, &m) || m.status) {
        fprintf(stderr, "bench_chain: 1000 elements: %s\n", m.status ? m.message : "child failed");
        return 1;
    }
    double mb = m.maxrss_kb / 1000.0; /* MB as /usr/bin/time's KB / 1000, the unit of the issue's 508 MB */
    printf("  1000 elements, 1 s, exact:  %7.1f s, peak %6.1f MB (target <= 256 MB, ~256 bytes per N^2: %.2f of it)\n",
           m.seconds, mb, mb / 256.0);
    return st;
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    int st = issue6();
    return issue10(quick) | st;
}
