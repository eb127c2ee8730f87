/*
 * The fit (issue 14, include/stickslip/fit/fit.h) on synthetic records made
 * by the model itself at another sample rate, with Gaussian noise of a
 * stated sigma: without noise the true values come back; with noise they
 * come back within the reported standard errors as often as a normal error
 * says (coverage over many seeds), for the pendulum and the lumped string,
 * with and without the measured drive; a fitted lag comes back; a parameter
 * the data cannot determine (the WOB beside both friction coefficients:
 * only mu W enters) is flagged; the fitted config written as INI loads back
 * to the same values.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "test_random.h"

static int memcheck(void)
{
    return getenv("STICKSLIP_MEMCHECK") != NULL;
}

static double gauss(rng *r)
{
    double u = u01(r), v = u01(r);
    return sqrt(-2.0 * log(u > 0.0 ? u : 1e-300)) * cos(2.0 * 3.14159265358979323846 * v);
}

/* a record built in memory */
typedef struct rec_builder {
    ss_record r;
    size_t cap;
} rec_builder;

static void add_sample(rec_builder *b, double t, const double v[SS_CHANNEL_COUNT])
{
    ss_record *r = &b->r;
    if (r->n && t == r->t[r->n - 1])
        r->n--; /* an event's two samples: the second stands */
    if (r->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 1024;
        r->t = realloc(r->t, b->cap * sizeof(double));
        for (int c = 0; c < SS_CHANNEL_COUNT; c++)
            if (!isnan(v[c]) || r->v[c])
                r->v[c] = realloc(r->v[c], b->cap * sizeof(double));
    }
    r->t[r->n] = t;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (r->v[c])
            r->v[c][r->n] = v[c];
    r->n++;
}

static int pendulum_row(void *user, const ss_sample *s)
{
    double v[SS_CHANNEL_COUNT] = {NAN, s->bit_speed, s->drive_torque, NAN, NAN, NAN};
    add_sample(user, s->t, v);
    return 0;
}

static int chain_row(void *user, const ss_chain_sample *s)
{
    double v[SS_CHANNEL_COUNT] = {s->drive_speed, s->bit_speed, s->bit_torque, s->surface_torque, NAN, NAN};
    add_sample(user, s->t, v);
    return 0;
}

static void record_free(rec_builder *b)
{
    free(b->r.t);
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        free(b->r.v[c]);
    memset(b, 0, sizeof *b);
}

/* Noise of sigma times each channel's range, channel by channel. */
static void add_noise(ss_record *r, double sigma, uint64_t seed, int first, int last)
{
    rng g = {seed * 0x9E3779B97F4A7C15ull + 1};
    for (int c = first; c <= last; c++) {
        if (!r->v[c])
            continue;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < r->n; i++) {
            lo = fmin(lo, r->v[c][i]);
            hi = fmax(hi, r->v[c][i]);
        }
        for (size_t i = 0; i < r->n; i++)
            r->v[c][i] += sigma * (hi - lo) * gauss(&g);
    }
}

static ss_config *paper_with(const char *const kv[][2], size_t n)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_paper(cfg, &err) == SS_OK, "%s", err.message);
    for (size_t i = 0; i < n; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s = %s: %s", kv[i][0], kv[i][1], err.message);
    return cfg;
}

static ss_config *config_with(const char *const kv[][2], size_t n)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    for (size_t i = 0; i < n; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s = %s: %s", kv[i][0], kv[i][1], err.message);
    return cfg;
}

static void pendulum_record(const ss_config *cfg, double step, double duration, rec_builder *b)
{
    ss_params p;
    ss_error err;
    CHECK(ss_config_resolve(cfg, &p, &err) == SS_OK, "%s", err.message);
    ss_system sys = ss_params_system(&p, 0);
    ss_run_options o;
    memset(&o, 0, sizeof o);
    o.start.kind = SS_START_REST;
    o.duration = duration;
    o.dt = step;
    memset(b, 0, sizeof *b);
    double nan6[SS_CHANNEL_COUNT] = {NAN, 0, 0, NAN, NAN, NAN};
    add_sample(b, 0.0, nan6); /* allocates the two channels */
    b->r.n = 0;
    CHECK(ss_trajectory_run(&sys, &o, pendulum_row, b, NULL, &err) >= 0, "%s", err.message);
}

static void chain_record(const ss_config *cfg, double step, double duration, rec_builder *b)
{
    ss_chain *ch = NULL;
    ss_chain_options o;
    ss_error err;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_solver(cfg, duration, step, &o, &err) == SS_OK, "%s", err.message);
    memset(b, 0, sizeof *b);
    double zero4[SS_CHANNEL_COUNT] = {0, 0, 0, 0, NAN, NAN};
    add_sample(b, 0.0, zero4);
    b->r.n = 0;
    if (ch)
        CHECK(ss_chain_run(ch, &o, chain_row, b, NULL, &err) >= 0, "%s", err.message);
    ss_chain_free(&ch);
}

static void set_param(ss_fit_options *o, const char *key, double lo, double hi)
{
    ss_fit_param *p = &o->param[o->n_params++];
    snprintf(p->key, sizeof p->key, "%s", key);
    p->lo = lo;
    p->hi = hi;
    p->start = NAN;
}

/* The pendulum of the paper's string, mu_S 0.85 and mu_K 0.5 (stick-slip
 * with a 4.5 s period), fitted from mu_S 0.7, mu_K 0.35. */
static const char *const pendulum_truth[][2] = {{"friction.mu_s", "0.85"}, {"friction.mu_k", "0.5"}};
static const char *const pendulum_guess[][2] = {{"friction.mu_s", "0.7"}, {"friction.mu_k", "0.35"}};

static void pendulum_options(ss_fit_options *o)
{
    ss_fit_options_default(o);
    set_param(o, "friction.mu_s", -INFINITY, INFINITY);
    set_param(o, "friction.mu_k", -INFINITY, INFINITY);
    o->weight[SS_CHANNEL_BIT_SPEED] = o->weight[SS_CHANNEL_BIT_TORQUE] = 1.0;
    o->window[0] = 5.0;
    o->window[1] = 14.0;
    o->model_dt = 2e-4;
    o->starts = 1;
}

static void test_pendulum_exact(void)
{
    ss_config *truth = paper_with(pendulum_truth, 2), *guess = paper_with(pendulum_guess, 2);
    rec_builder b;
    pendulum_record(truth, 1.3e-3, 14.0, &b); /* 1.3 ms: not the model's step */
    ss_fit_options o;
    pendulum_options(&o);
    ss_fit_result r;
    ss_error err;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        /* the model sampled every 0.2 ms, linear between: its error at the
         * record's times is O(dt^2 w'') away from the kinks, so the values
         * come back to about 1e-4 */
        CHECK_REL(r.value[0], 0.85, 1e-4, "pendulum mu_s, no noise");
        CHECK_REL(r.value[1], 0.5, 1e-4, "pendulum mu_k, no noise");
        CHECK(r.identified[0] && r.identified[1], "both identified");
        CHECK(r.quality.nrmse[SS_CHANNEL_BIT_SPEED] < 1e-3, "nrmse %g", r.quality.nrmse[SS_CHANNEL_BIT_SPEED]);
        CHECK(isnan(r.quality.nrmse[SS_CHANNEL_SURFACE_TORQUE]), "not a target: NAN");
        /* the record's and the model's stick-slip figures agree */
        CHECK_REL(r.quality.model.period, r.quality.measured.period, 1e-3, "period");
        CHECK(r.quality.baseline_nrmse_bit_speed > 0.2, "baseline %g", r.quality.baseline_nrmse_bit_speed);
        /* the fitted config holds the values */
        double v;
        CHECK(ss_config_number(r.fitted, "friction.mu_s", &v) && v == r.value[0], "fitted config");
        ss_fit_result_free(&r);
    }
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* Coverage: over many seeds the true value lies within 2 standard errors
 * about 95 % of the time, and (estimate - truth) / error has an RMS near 1. */
static void test_pendulum_coverage(void)
{
    int seeds = memcheck() ? 2 : 40;
    ss_config *truth = paper_with(pendulum_truth, 2), *guess = paper_with(pendulum_guess, 2);
    rec_builder clean;
    pendulum_record(truth, 1.3e-3, 14.0, &clean);
    const double want[2] = {0.85, 0.5};
    int inside = 0, total = 0;
    double zz = 0.0;
    for (int s = 0; s < seeds; s++) {
        rec_builder b;
        memset(&b, 0, sizeof b);
        b.r.n = clean.r.n;
        b.r.t = malloc(clean.r.n * sizeof(double));
        memcpy(b.r.t, clean.r.t, clean.r.n * sizeof(double));
        for (int c = 0; c < SS_CHANNEL_COUNT; c++)
            if (clean.r.v[c]) {
                b.r.v[c] = malloc(clean.r.n * sizeof(double));
                memcpy(b.r.v[c], clean.r.v[c], clean.r.n * sizeof(double));
            }
        add_noise(&b.r, 0.03, (uint64_t)s + 1, SS_CHANNEL_BIT_SPEED, SS_CHANNEL_BIT_TORQUE); /* sigma: 3 % of range */
        ss_fit_options o;
        pendulum_options(&o);
        ss_fit_result r;
        ss_error err;
        int st = ss_fit_run(guess, &b.r, &o, &r, &err);
        CHECK(st == SS_OK, "seed %d: %s", s, err.message);
        if (!st) {
            for (int j = 0; j < 2; j++) {
                double z = (r.value[j] - want[j]) / r.std_error[j];
                inside += fabs(z) <= 2.0;
                zz += z * z;
                total++;
            }
            ss_fit_result_free(&r);
        }
        record_free(&b);
    }
    if (!memcheck() && total) {
        double rms = sqrt(zz / total);
        /* 80 values at 95 %: fewer than 68 inside has probability below 1e-4 */
        CHECK(inside >= 68, "coverage: %d of %d within 2 standard errors", inside, total);
        CHECK(rms > 0.6 && rms < 1.5, "RMS of (estimate - truth) / error: %g", rms);
        printf("pendulum coverage: %d of %d within 2 standard errors, RMS z %.3f\n", inside, total, rms);
    }
    record_free(&clean);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* A lag of the bit speed's sensor, fitted with the friction. */
static void test_lag(void)
{
    ss_config *truth = paper_with(pendulum_truth, 2), *guess = paper_with(pendulum_guess, 2);
    rec_builder b;
    pendulum_record(truth, 1e-3, 14.0, &b);
    /* the bit speed's sensor lags 30 ms: the value at t is the speed at t - 0.03 */
    const double lag = 0.03;
    size_t shift = 30;
    for (size_t i = b.r.n; i-- > shift;)
        b.r.v[SS_CHANNEL_BIT_SPEED][i] = b.r.v[SS_CHANNEL_BIT_SPEED][i - shift];
    CHECK(fabs(b.r.t[shift] - lag) < 1e-12, "the record's step is 1 ms: t[30] = %g", b.r.t[shift]);
    ss_fit_options o;
    pendulum_options(&o);
    set_param(&o, "lag.bit_speed", -INFINITY, INFINITY);
    ss_fit_result r;
    ss_error err;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        CHECK_CLOSE(r.lag[SS_CHANNEL_BIT_SPEED], lag, 1e-4, "fitted lag");
        CHECK_REL(r.value[0], 0.85, 1e-3, "mu_s with the lag");
        CHECK_REL(r.value[1], 0.5, 1e-3, "mu_k with the lag");
        ss_fit_result_free(&r);
    }
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* Only mu W enters the friction torques (Eqs. 9, 11): with the WOB free
 * beside both coefficients one direction is not determined. */
static void test_identifiability(void)
{
    ss_config *truth = paper_with(pendulum_truth, 2), *guess = paper_with(pendulum_guess, 2);
    rec_builder b;
    pendulum_record(truth, 1.3e-3, 14.0, &b);
    add_noise(&b.r, 0.01, 7, SS_CHANNEL_BIT_SPEED, SS_CHANNEL_BIT_TORQUE);
    ss_fit_options o;
    pendulum_options(&o);
    set_param(&o, "bit.wob", -INFINITY, INFINITY);
    ss_fit_result r;
    ss_error err;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        int flagged = 0;
        for (size_t j = 0; j < r.n; j++)
            flagged += !r.identified[j];
        CHECK(flagged >= 1 && !r.identified[2], "the WOB is reported as not determined (flagged %d)", flagged);
        CHECK(!isfinite(r.std_error[2]) || r.std_error[2] > 0.5 * r.value[2] ||
                  fabs(r.correlation[0][2]) > 0.99 || fabs(r.correlation[1][2]) > 0.99,
              "a huge error or a correlation near 1: error %g of %g, correlations %g %g", r.std_error[2], r.value[2],
              r.correlation[0][2], r.correlation[1][2]);
        ss_fit_result_free(&r);
    }
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* The one-element lumped string (the pendulum's J and K) under a PI drive
 * whose speed the record holds: fitted with the measured drive. */
static void test_measured_drive(void)
{
    if (memcheck())
        return; /* CVODE restarted at each of the record's samples: minutes under valgrind */
    const char *const base[][2] = {
        {"string.model", "lumped"}, {"lumped.inertia", "124.69"}, {"lumped.stiffness", "335.57"},
        {"damping.ratio", "0.05"},  {"drive.mode", "pi"},         {"drive.inertia", "2000"},
        {"drive.rpm", "60"},        {"drive.kp", "3000"},         {"drive.ki", "1000"},
        {"bit.wob", "100e3"},       {"bit.radius", "0.108"},
    };
    ss_config *truth = config_with(base, sizeof base / sizeof base[0]);
    ss_config *guess = config_with(base, sizeof base / sizeof base[0]);
    ss_error err;
    CHECK(ss_config_set(truth, "friction.mu_s", "0.8", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(truth, "friction.mu_k", "0.5", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(guess, "friction.mu_s", "0.65", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(guess, "friction.mu_k", "0.4", &err) == SS_OK, "%s", err.message);
    rec_builder b;
    chain_record(truth, 2e-3, 12.0, &b);
    ss_fit_options o;
    ss_fit_options_default(&o);
    set_param(&o, "friction.mu_s", -INFINITY, INFINITY);
    set_param(&o, "friction.mu_k", -INFINITY, INFINITY);
    o.weight[SS_CHANNEL_BIT_SPEED] = o.weight[SS_CHANNEL_SURFACE_TORQUE] = 1.0;
    o.window[0] = 6.0;
    o.window[1] = 11.9;
    o.measured_drive = 1;
    o.starts = 1;
    ss_fit_result r;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        /* the drive's speed is followed linearly between the record's 2 ms
         * samples: an error of O(h^2 w0'') in the imposed speed */
        CHECK_REL(r.value[0], 0.8, 1e-3, "mu_s, measured drive");
        CHECK_REL(r.value[1], 0.5, 1e-3, "mu_k, measured drive");
        CHECK(r.quality.measured.breakaways >= 2, "the record stick-slips (%ld breakaways)",
              r.quality.measured.breakaways);
        ss_fit_result_free(&r);
    }
    /* with noise, within 3 standard errors */
    add_noise(&b.r, 0.02, 3, SS_CHANNEL_BIT_SPEED, SS_CHANNEL_SURFACE_TORQUE);
    st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        CHECK(fabs(r.value[0] - 0.8) <= 3.0 * r.std_error[0], "mu_s %g +- %g", r.value[0], r.std_error[0]);
        CHECK(fabs(r.value[1] - 0.5) <= 3.0 * r.std_error[1], "mu_k %g +- %g", r.value[1], r.std_error[1]);
        ss_fit_result_free(&r);
    }
    /* the pendulum turns at constant speed: a measured drive is refused */
    ss_config *pendulum = paper_with(pendulum_guess, 2);
    st = ss_fit_run(pendulum, &b.r, &o, &r, &err);
    CHECK(st == SS_ERR_INPUT && strcmp(err.key, "--drive") == 0, "pendulum + measured drive: %d %s", st, err.message);
    ss_config_free(&pendulum);
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* A 20-element string, three parameters, noise. */
static void test_lumped_string(void)
{
    if (memcheck())
        return;
    const char *const base[][2] = {{"string.model", "lumped"}, {"string.elements", "20"}};
    ss_config *truth = paper_with(base, 2), *guess = paper_with(base, 2);
    ss_error err;
    const char *const t[][2] = {{"friction.mu_s", "0.8"}, {"friction.mu_k", "0.5"}, {"damping.ratio", "0.1"}};
    const char *const g[][2] = {{"friction.mu_s", "0.7"}, {"friction.mu_k", "0.4"}, {"damping.ratio", "0.05"}};
    for (int i = 0; i < 3; i++) {
        CHECK(ss_config_set(truth, t[i][0], t[i][1], &err) == SS_OK, "%s", err.message);
        CHECK(ss_config_set(guess, g[i][0], g[i][1], &err) == SS_OK, "%s", err.message);
    }
    rec_builder b;
    chain_record(truth, 1.7e-3, 12.0, &b);
    add_noise(&b.r, 0.02, 11, SS_CHANNEL_BIT_SPEED, SS_CHANNEL_SURFACE_TORQUE);
    ss_fit_options o;
    ss_fit_options_default(&o);
    for (int i = 0; i < 3; i++)
        set_param(&o, t[i][0], -INFINITY, INFINITY);
    o.weight[SS_CHANNEL_BIT_SPEED] = o.weight[SS_CHANNEL_SURFACE_TORQUE] = 1.0;
    o.window[0] = 6.0;
    o.window[1] = 11.9;
    o.starts = 1;
    ss_fit_result r;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        const double want[3] = {0.8, 0.5, 0.1};
        for (int j = 0; j < 3; j++)
            CHECK(fabs(r.value[j] - want[j]) <= 3.0 * r.std_error[j], "%s %g +- %g, truth %g", r.key[j], r.value[j],
                  r.std_error[j], want[j]);
        ss_fit_result_free(&r);
    }
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* Friction with memory: the LuGre law on the one-element string (CVODE),
 * its T_S and T_K found again from a record of itself, and both
 * determined although correlated. */
static void test_lugre(void)
{
    if (memcheck())
        return;
    const char *const base[][2] = {
        {"string.model", "lumped"},        {"lumped.inertia", "124.7"},      {"lumped.stiffness", "335.6"},
        {"drive.rpm", "100"},              {"friction.law", "lugre"},        {"friction.stribeck_speed", "1"},
        {"friction.presliding_angle", "1e-3"}, {"damping.ratio", "0.1"},     {"damping.model", "kelvin-voigt"},
    };
    ss_config *truth = config_with(base, sizeof base / sizeof base[0]);
    ss_config *guess = config_with(base, sizeof base / sizeof base[0]);
    ss_error err;
    CHECK(ss_config_set(truth, "friction.static_torque", "9792", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(truth, "friction.kinetic_torque", "5760", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(guess, "friction.static_torque", "9000", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(guess, "friction.kinetic_torque", "5000", &err) == SS_OK, "%s", err.message);
    rec_builder b;
    chain_record(truth, 5e-3, 20.0, &b);
    add_noise(&b.r, 0.01, 5, SS_CHANNEL_BIT_SPEED, SS_CHANNEL_SURFACE_TORQUE);
    ss_fit_options o;
    ss_fit_options_default(&o);
    set_param(&o, "friction.static_torque", -INFINITY, INFINITY);
    set_param(&o, "friction.kinetic_torque", -INFINITY, INFINITY);
    o.weight[SS_CHANNEL_BIT_SPEED] = o.weight[SS_CHANNEL_SURFACE_TORQUE] = 1.0;
    o.window[0] = 10.0;
    o.window[1] = 19.9;
    o.starts = 1;
    ss_fit_result r;
    int st = ss_fit_run(guess, &b.r, &o, &r, &err);
    CHECK(st == SS_OK, "%s", err.message);
    if (!st) {
        CHECK(fabs(r.value[0] - 9792) <= 3.0 * r.std_error[0], "T_S %g +- %g", r.value[0], r.std_error[0]);
        CHECK(fabs(r.value[1] - 5760) <= 3.0 * r.std_error[1], "T_K %g +- %g", r.value[1], r.std_error[1]);
        CHECK(r.identified[0] && r.identified[1], "both determined (correlation %g)", r.correlation[0][1]);
        ss_fit_result_free(&r);
    }
    record_free(&b);
    ss_config_free(&truth);
    ss_config_free(&guess);
}

/* ss_config_format_ini: the text loads back to the same config. */
static void test_ini_round_trip(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *text = "[string]\nmodel = lumped\nelements = 7\n[section.1]\nname = drill pipe\nlength = 2800 m\n"
                       "od = 5 in\nid = 4.276 in\n[section.2]\nlength = 200\nod = 0.1651\nid = 0.05715\n"
                       "[material]\ndensity = 7850\nshear_modulus = 80e9\n[bit]\nradius = 0.108\nwob = 160e3\n"
                       "[friction]\nmu_s = 0.8 0.9\nmu_k = 0.123456789012345678\n[damping]\nratio = 0.05\n"
                       "[drive]\nmode = pi\ninertia = 2000\nrpm = 60\n[schedule]\n0 = drive.rpm 0\n1 = drive.rpm 100 over 10\n"
                       "30 = bit.on_bottom false\n";
    CHECK(ss_config_load_string(cfg, text, "round-trip", &err) == SS_OK, "%s", err.message);
    char *ini = NULL, *again = NULL;
    CHECK(ss_config_format_ini(cfg, &ini, &err) == SS_OK, "%s", err.message);
    ss_config *back = ss_config_create();
    CHECK(ini && ss_config_load_string(back, ini, "formatted", &err) == SS_OK, "%s\n%s", err.message, ini);
    CHECK(ss_config_format_ini(back, &again, &err) == SS_OK, "%s", err.message);
    CHECK(ini && again && strcmp(ini, again) == 0, "formatted twice:\n%s\n---\n%s", ini, again);
    ss_params a, b;
    CHECK(ss_config_resolve(cfg, &a, &err) == SS_OK && ss_config_resolve(back, &b, &err) == SS_OK, "%s", err.message);
    CHECK(a.kinetic_torque == b.kinetic_torque && a.static_torque[1] == b.static_torque[1] && a.n_cases == 2,
          "the same friction: %.17g %.17g", a.kinetic_torque, b.kinetic_torque);
    free(ini);
    free(again);
    ss_config_free(&cfg);
    ss_config_free(&back);
}

int main(void)
{
    test_ini_round_trip();
    test_pendulum_exact();
    test_lag();
    test_identifiability();
    test_measured_drive();
    test_pendulum_coverage();
    test_lumped_string();
    test_lugre();
    return check_report("test_fit");
}
