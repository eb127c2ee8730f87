/*
 * The fit (include/stickslip/fit/fit.h): the free parameters mapped to
 * unbounded variables (logistic between two bounds, logarithmic against
 * one, scaled identity without), GSL's trust-region least squares on the
 * residuals of src/fit/fit_compare.c from several starts (the config's or a
 * closed form's value first, then Sobol' points), the best optimum kept,
 * and its standard errors from the Jacobian in the parameters' own units:
 * C = A B A with A = (J^T J)^-1 and B = J^T diag(s_k^2) J, s_k^2 each
 * target's residual variance (the sandwich form; docs/fit.md, section 3).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/gsl_library.h"
#include "fit/fit_compare.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"

enum bound_kind { FREE = 0, LOWER = 1, UPPER = 2, BOTH = 3 };

typedef struct parameter {
    const char *key;
    int lag_channel; /* >= 0: a lag of this channel, else a config key */
    int kind;        /* enum bound_kind */
    double lo, hi, scale;
} parameter;

typedef struct problem {
    const ss_gsl_library *gsl;
    const ss_fit_options *o;
    ss_config *cfg; /* the config being tried */
    const ss_record *rec;
    fit_window win;
    ss_speed_profile drive; /* the record's top-drive speed from t = 0, or n = 0 */
    double duration, dt;
    fit_trace trace;
    parameter par[SS_FIT_MAX_PARAMS];
    size_t p, n;
    double lags[SS_CHANNEL_COUNT];
    size_t runs;
    int failed;         /* a model error other than an input error: err holds it */
    ss_error *err;
    ss_error last_input; /* the last input error a trial point gave */
    int input_errors;
} problem;

static double to_value(const parameter *q, double u)
{
    switch (q->kind) {
    case BOTH:
        return q->lo + (q->hi - q->lo) / (1.0 + exp(-u));
    case LOWER:
        return q->lo + q->scale * exp(u);
    case UPPER:
        return q->hi - q->scale * exp(u);
    default:
        return q->scale * u;
    }
}

/* d value / d u at value v */
static double slope_at(const parameter *q, double v)
{
    switch (q->kind) {
    case BOTH:
        return (v - q->lo) * (q->hi - v) / (q->hi - q->lo);
    case LOWER:
        return v - q->lo;
    case UPPER:
        return q->hi - v;
    default:
        return q->scale;
    }
}

/* a value strictly inside the bounds, its u */
static double to_free(const parameter *q, double v)
{
    double w = q->kind == BOTH ? q->hi - q->lo : fmax(fabs(v), 1e-3);
    double margin = 1e-6 * w;
    if ((q->kind == LOWER || q->kind == BOTH) && v < q->lo + margin)
        v = q->lo + margin;
    if ((q->kind == UPPER || q->kind == BOTH) && v > q->hi - margin)
        v = q->hi - margin;
    switch (q->kind) {
    case BOTH:
        return log((v - q->lo) / (q->hi - v));
    case LOWER:
        return log((v - q->lo) / q->scale);
    case UPPER:
        return log((q->hi - v) / q->scale);
    default:
        return v / q->scale;
    }
}

/* Sets the trial values into the config and runs the model; SS_OK, or the
 * error (an input error is a trial point the model refuses). */
static int run_at(problem *pb, const double *value, ss_error *err)
{
    for (size_t j = 0; j < SS_CHANNEL_COUNT; j++)
        pb->lags[j] = 0.0;
    for (size_t j = 0; j < pb->p; j++) {
        const parameter *q = &pb->par[j];
        if (q->lag_channel >= 0) {
            pb->lags[q->lag_channel] = value[j];
            continue;
        }
        int st = ss_config_set_number(pb->cfg, q->key, value[j], err);
        if (st)
            return st;
    }
    pb->runs++;
    int st = fit_model_run(pb->cfg, pb->o->case_index, pb->drive.n ? &pb->drive : NULL, pb->duration, pb->dt,
                           &pb->trace, err);
    if (!st)
        fit_window_sample(&pb->win, &pb->trace, pb->lags);
    return st;
}

static int residual_fn(const gsl_vector *x, void *user, gsl_vector *f)
{
    problem *pb = user;
    double value[SS_FIT_MAX_PARAMS];
    for (size_t j = 0; j < pb->p; j++)
        value[j] = to_value(&pb->par[j], x->data[j * x->stride]);
    ss_error e;
    int st = run_at(pb, value, &e);
    if (st == SS_ERR_INPUT) {
        /* a point the model refuses (mu_s below mu_k, say): a cost far above
         * any real misfit, so that the trust region steps back */
        pb->last_input = e;
        pb->input_errors++;
        for (size_t i = 0; i < pb->n; i++)
            f->data[i * f->stride] = 10.0;
        return GSL_SUCCESS;
    }
    if (st) {
        *pb->err = e;
        pb->failed = 1;
        return GSL_EFAILED;
    }
    double *r = malloc(pb->n * sizeof *r);
    if (!r) {
        ss_error_set(pb->err, SS_ERR_NOMEM, "", "out of memory");
        pb->failed = 1;
        return GSL_ENOMEM;
    }
    fit_window_residuals(&pb->win, r);
    for (size_t i = 0; i < pb->n; i++)
        f->data[i * f->stride] = r[i];
    free(r);
    return GSL_SUCCESS;
}

void ss_fit_options_default(ss_fit_options *o)
{
    memset(o, 0, sizeof *o);
    o->window[0] = o->window[1] = NAN;
    o->max_lag = 0.25;
    o->starts = 4;
    o->max_iterations = 100;
    o->method = SS_FIT_LMACCEL;
}

void ss_fit_result_free(ss_fit_result *r)
{
    if (r)
        ss_config_free(&r->fitted);
}

/* The value a key holds in cfg (or its default); 0 when it has none. */
static int config_value(const ss_config *cfg, const char *key, double *v)
{
    if (ss_config_number(cfg, key, v))
        return 1;
    const ss_setting *s = ss_setting_find(key);
    if (s && s->default_value) {
        char *end;
        *v = strtod(s->default_value, &end);
        return end != s->default_value && isfinite(*v);
    }
    return 0;
}

/* Closed-form starts for the friction (docs/fit.md, section 2): over the
 * window, T_K is the mean torque on the bit while it slips (the bit's
 * J dw/dt averages to zero over a slip that starts and ends at rest), T_S
 * the torque at the breakaways; without a bit speed, the mean and the peak
 * torque. NAN when the record has no torque. */
static void friction_starts(const fit_window *w, const ss_params *p, double stuck_speed, double *ts, double *tk)
{
    const ss_record *r = w->rec;
    const double *tq = r->v[SS_CHANNEL_BIT_TORQUE] ? r->v[SS_CHANNEL_BIT_TORQUE] : r->v[SS_CHANNEL_SURFACE_TORQUE];
    const double *bit = r->v[SS_CHANNEL_BIT_SPEED];
    *ts = *tk = NAN;
    if (!tq)
        return;
    double slip_sum = 0.0, brk_sum = 0.0, sum = 0.0, peak = -INFINITY;
    long slips = 0, breaks = 0;
    int stuck_state = 0;
    size_t last_stuck = 0;
    for (size_t k = 0; k < w->n; k++) {
        size_t i = w->i0 + k;
        sum += tq[i];
        peak = tq[i] > peak ? tq[i] : peak;
        if (!bit)
            continue;
        double a = fabs(bit[i]);
        if (a <= stuck_speed) {
            stuck_state = 1;
            last_stuck = i;
        } else if (a > 3.0 * stuck_speed) {
            slip_sum += tq[i];
            slips++;
            if (stuck_state) {
                /* a breakaway: the torque the bit held last */
                brk_sum += tq[last_stuck];
                breaks++;
                stuck_state = 0;
            }
        }
    }
    (void)p;
    *tk = slips > 0 ? slip_sum / (double)slips : sum / (double)w->n;
    *ts = breaks > 0 ? brk_sum / (double)breaks : peak;
    if (!(*ts >= *tk && *tk >= 0.0))
        *ts = *tk = NAN; /* no plausible pair: the config's values instead */
}

static int setup_parameters(problem *pb, const ss_config *cfg, double *start, int *guessed, ss_error *err)
{
    const ss_fit_options *o = pb->o;
    const ss_record *r = pb->rec;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    ss_fit_quality q0;
    fit_window_sample(&pb->win, &pb->trace, NULL); /* the config's own run, at the record's times */
    fit_window_quality(&pb->win, &pb->trace, p.table_speed, &q0); /* for the stuck speed only */
    double ts, tk;
    friction_starts(&pb->win, &p, q0.stuck_speed, &ts, &tk);
    double wob = p.wob, radius = p.effective_radius;
    if (r->v[SS_CHANNEL_WOB]) {
        double s = 0.0;
        for (size_t k = 0; k < pb->win.n; k++)
            s += r->v[SS_CHANNEL_WOB][pb->win.i0 + k];
        wob = s / (double)pb->win.n;
    }
    for (size_t j = 0; j < o->n_params; j++) {
        const ss_fit_param *fp = &o->param[j];
        parameter *q = &pb->par[j];
        q->key = fp->key;
        q->lag_channel = -1;
        double lo = fp->lo, hi = fp->hi, v = fp->start;
        if (strncmp(fp->key, "lag.", 4) == 0) {
            int c = ss_channel_find(fp->key + 4);
            if (c < 0 || c == SS_CHANNEL_WOB)
                return ss_error_set(err, SS_ERR_INPUT, "--lag", "--lag %s: no such channel (bit_speed, bit_torque, "
                                    "surface_torque, drive_torque, drive_speed)", fp->key + 4);
            if (!(o->weight[c] > 0.0))
                return ss_error_set(err, SS_ERR_INPUT, "--lag", "--lag %s: %s is no target, so its lag does not "
                                    "matter", fp->key + 4, fp->key + 4);
            q->lag_channel = c;
            if (!isfinite(lo))
                lo = -o->max_lag;
            if (!isfinite(hi))
                hi = o->max_lag;
            if (isnan(v))
                v = 0.0;
        } else {
            const ss_setting *s = ss_setting_find(fp->key);
            if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST))
                return ss_error_set(err, SS_ERR_INPUT, "--fit", "--fit %s: %s", fp->key,
                                    s ? "not a numeric key" : "no such key (stickslip keys lists them)");
            if (isfinite(s->min) && !(lo > s->min))
                lo = s->min;
            if (isnan(v)) {
                double guess = NAN;
                if (strcmp(fp->key, "friction.kinetic_torque") == 0)
                    guess = tk;
                else if (strcmp(fp->key, "friction.static_torque") == 0)
                    guess = ts;
                else if (strcmp(fp->key, "friction.mu_k") == 0)
                    guess = tk / (wob * radius);
                else if (strcmp(fp->key, "friction.mu_s") == 0)
                    guess = ts / (wob * radius);
                if (isfinite(guess) && guess > lo && guess < hi) {
                    v = guess;
                    guessed[j] = 1;
                } else if (!config_value(cfg, fp->key, &v))
                    v = isfinite(lo) && isfinite(hi) ? 0.5 * (lo + hi) : NAN;
                if (isnan(v))
                    return ss_error_set(err, SS_ERR_INPUT, "--fit", "--fit %s: no starting value: give it in the "
                                        "config or bounds KEY=LO:HI", fp->key);
            }
        }
        if (!(lo < hi))
            return ss_error_set(err, SS_ERR_INPUT, fp->key[0] == 'l' && q->lag_channel >= 0 ? "--lag" : "--fit",
                                "%s: bounds %g:%g leave nothing to fit", fp->key, lo, hi);
        q->lo = lo;
        q->hi = hi;
        q->kind = (isfinite(lo) ? LOWER : 0) | (isfinite(hi) ? UPPER : 0);
        if (v < lo || v > hi)
            v = q->kind == BOTH ? 0.5 * (lo + hi) : q->kind == LOWER ? lo + fmax(fabs(lo), 1.0) : hi - fmax(fabs(hi), 1.0);
        q->scale = q->kind == FREE ? fmax(fabs(v), 1e-3) : 1.0;
        start[j] = v;
        for (size_t k = 0; k < j; k++)
            if (strcmp(pb->par[k].key, q->key) == 0)
                return ss_error_set(err, SS_ERR_INPUT, "--fit", "%s is fitted twice", q->key);
    }
    return SS_OK;
}

extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
                   double *work, const int *lwork, int *info, size_t jobz_len, size_t uplo_len);

/* Parameters the data determine only in a combination: an eigenvalue of
 * the correlation matrix (of the parameters with finite errors) below
 * 1e-3, a variance inflation above 1000, flags every parameter whose
 * share of that eigenvector exceeds 0.25 (LAPACK's dsyev; docs/fit.md,
 * section 3). Finite-difference noise gives a degenerate direction a small
 * but false curvature, so its errors can look modest; its correlations do
 * not. */
static void flag_combinations(size_t p, ss_fit_result *out)
{
    int idx[SS_FIT_MAX_PARAMS], m = 0;
    for (size_t r = 0; r < p; r++)
        if (isfinite(out->std_error[r]) && out->std_error[r] > 0.0)
            idx[m++] = (int)r;
    if (m < 2)
        return;
    double a[SS_FIT_MAX_PARAMS * SS_FIT_MAX_PARAMS], w[SS_FIT_MAX_PARAMS], work[64 * SS_FIT_MAX_PARAMS];
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++)
            a[j * m + i] = i == j ? 1.0 : out->correlation[idx[i]][idx[j]];
    int lwork = (int)(sizeof work / sizeof work[0]), info = 0;
    dsyev_("V", "L", &m, a, &m, w, work, &lwork, &info, 1, 1);
    if (info != 0)
        return;
    for (int k = 0; k < m && w[k] < 1e-3; k++) /* ascending */
        for (int i = 0; i < m; i++)
            if (fabs(a[k * m + i]) > 0.25)
                out->identified[idx[i]] = 0;
}

/* The Jacobian of the residuals in the parameters' own units at value[] and
 * the residuals there: J_theta = J_u / (d theta / d u). */
static void covariance(const problem *pb, const ss_gsl_library *gsl, const gsl_matrix *ju, const gsl_vector *f,
                       const double *value, ss_fit_result *out)
{
    size_t n = pb->n, p = pb->p;
    gsl_matrix *j = gsl->matrix_alloc(n, p), *a = gsl->matrix_alloc(p, p);
    if (!j || !a)
        goto done;
    for (size_t c = 0; c < p; c++) {
        double d = slope_at(&pb->par[c], value[c]);
        for (size_t i = 0; i < n; i++)
            j->data[i * j->tda + c] = d != 0.0 ? ju->data[i * ju->tda + c] / d : 0.0;
    }
    gsl->covar(j, 0.0, a);
    /* each target's residual variance, with p degrees of freedom shared out */
    size_t targets = fit_window_targets(&pb->win), per = pb->win.n;
    double dof = (double)n - (double)p, var[SS_CHANNEL_COUNT];
    for (size_t k = 0; k < targets; k++) {
        double ss = 0.0;
        for (size_t i = k * per; i < (k + 1) * per; i++)
            ss += f->data[i * f->stride] * f->data[i * f->stride];
        var[k] = dof > 0.0 ? ss / ((double)per * dof / (double)n) : INFINITY;
    }
    double b[SS_FIT_MAX_PARAMS][SS_FIT_MAX_PARAMS] = {{0}};
    for (size_t i = 0; i < n; i++) {
        double v = var[i / per];
        const double *row = j->data + i * j->tda;
        for (size_t r = 0; r < p; r++)
            for (size_t c = 0; c < p; c++)
                b[r][c] += v * row[r] * row[c];
    }
    double ab[SS_FIT_MAX_PARAMS][SS_FIT_MAX_PARAMS] = {{0}}, cov[SS_FIT_MAX_PARAMS][SS_FIT_MAX_PARAMS] = {{0}};
    for (size_t r = 0; r < p; r++)
        for (size_t c = 0; c < p; c++)
            for (size_t k = 0; k < p; k++)
                ab[r][c] += a->data[r * a->tda + k] * b[k][c];
    for (size_t r = 0; r < p; r++)
        for (size_t c = 0; c < p; c++)
            for (size_t k = 0; k < p; k++)
                cov[r][c] += ab[r][k] * a->data[k * a->tda + c];
    for (size_t r = 0; r < p; r++) {
        double colnorm = 0.0;
        for (size_t i = 0; i < n; i++)
            colnorm += j->data[i * j->tda + r] * j->data[i * j->tda + r];
        /* a column GSL left out (it depends on the others) or that is zero */
        int lost = !(colnorm > 0.0) || !(a->data[r * a->tda + r] > 0.0) || !isfinite(cov[r][r]);
        out->std_error[r] = lost ? INFINITY : sqrt(fmax(cov[r][r], 0.0));
    }
    for (size_t r = 0; r < p; r++)
        for (size_t c = 0; c < p; c++) {
            double d = out->std_error[r] * out->std_error[c];
            out->correlation[r][c] = r == c ? 1.0 : isfinite(d) && d > 0.0 ? cov[r][c] / d : NAN;
        }
    for (size_t r = 0; r < p; r++) {
        const parameter *q = &pb->par[r];
        double size = q->lag_channel >= 0 ? 0.25 * (q->hi - q->lo) : 0.5 * fabs(value[r]);
        out->identified[r] = isfinite(out->std_error[r]) && out->std_error[r] <= size;
    }
    flag_combinations(p, out);
done:
    if (j)
        gsl->matrix_free(j);
    if (a)
        gsl->matrix_free(a);
}

/* One optimisation from u0; its cost, the workspace kept in *best when it
 * beats *best_cost. */
static int optimise(problem *pb, const double *u0, gsl_multifit_nlinear_workspace *w, double *cost, int *converged,
                    int *gsl_status, ss_error *err)
{
    const ss_gsl_library *gsl = pb->gsl;
    gsl_multifit_nlinear_fdf fdf;
    memset(&fdf, 0, sizeof fdf);
    fdf.f = residual_fn;
    fdf.n = pb->n;
    fdf.p = pb->p;
    fdf.params = pb;
    gsl_vector *x = gsl->vector_alloc(pb->p);
    if (!x)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    for (size_t j = 0; j < pb->p; j++)
        x->data[j * x->stride] = u0[j];
    int st = gsl->init(x, &fdf, w);
    gsl->vector_free(x);
    if (pb->failed)
        return err->status;
    if (st)
        return ss_error_set(err, SS_ERR_NUMERIC, "--fit", "the fit could not start: %s", gsl->strerror(st));
    int info = 0;
    st = gsl->driver((size_t)pb->o->max_iterations, 1e-8, 1e-8, 1e-10, NULL, NULL, &info, w);
    if (pb->failed)
        return err->status;
    *converged = st == GSL_SUCCESS;
    *gsl_status = st;
    const gsl_vector *f = gsl->residual(w);
    double c = 0.0;
    for (size_t i = 0; i < pb->n; i++)
        c += f->data[i * f->stride] * f->data[i * f->stride];
    *cost = c;
    return SS_OK;
}

static const gsl_multifit_nlinear_trs *method_of(const ss_gsl_library *gsl, int method)
{
    return method == SS_FIT_LM ? gsl->trs_lm : method == SS_FIT_DOGLEG ? gsl->trs_dogleg : gsl->trs_lmaccel;
}

static int build_drive(problem *pb, ss_error *err)
{
    const ss_record *r = pb->rec;
    if (!pb->o->measured_drive)
        return SS_OK;
    if (!r->v[SS_CHANNEL_DRIVE_SPEED])
        return ss_error_set(err, SS_ERR_INPUT, "--drive", "--drive measured: the record has no drive_speed column");
    pb->drive.t = malloc(r->n * sizeof(double));
    pb->drive.speed = malloc(r->n * sizeof(double));
    if (!pb->drive.t || !pb->drive.speed)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    for (size_t i = 0; i < r->n; i++) {
        pb->drive.t[i] = r->t[i] - r->t[0];
        pb->drive.speed[i] = r->v[SS_CHANNEL_DRIVE_SPEED][i];
    }
    pb->drive.n = r->n;
    return SS_OK;
}

static double model_step(const ss_fit_options *o, const fit_window *w)
{
    if (o->model_dt > 0.0)
        return o->model_dt;
    return w->step < 1e-3 ? w->step : 1e-3;
}

static void problem_free(problem *pb)
{
    fit_window_free(&pb->win);
    fit_trace_free(&pb->trace);
    free(pb->drive.t);
    free(pb->drive.speed);
    ss_config_free(&pb->cfg);
}

static int problem_init(problem *pb, const ss_config *cfg, const ss_record *rec, const ss_fit_options *o, double t0,
                        double t1, ss_error *err)
{
    memset(pb, 0, sizeof *pb);
    pb->o = o;
    pb->rec = rec;
    pb->err = err;
    int st = fit_window_init(&pb->win, rec, o, t0, t1, err);
    if (st)
        return st;
    if (!(pb->cfg = ss_config_copy(cfg)))
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    if ((st = build_drive(pb, err)))
        return st;
    double max_lag = 0.0;
    for (size_t j = 0; j < o->n_params; j++)
        if (strncmp(o->param[j].key, "lag.", 4) == 0)
            max_lag = fmax(max_lag, fmax(fabs(o->param[j].lo), fabs(o->param[j].hi)));
    max_lag = isfinite(max_lag) && max_lag > o->max_lag ? max_lag : o->max_lag;
    pb->dt = model_step(o, &pb->win);
    pb->duration = pb->win.t1 - rec->t[0] + max_lag + 2.0 * pb->dt;
    pb->n = pb->win.n * fit_window_targets(&pb->win);
    return SS_OK;
}

int ss_fit_evaluate(const ss_config *cfg, const ss_record *rec, const ss_fit_options *o, double t0, double t1,
                    const double *lags, ss_fit_quality *q, ss_fit_series *series, ss_error *err)
{
    problem pb;
    int st = problem_init(&pb, cfg, rec, o, t0, t1, err);
    ss_params p;
    if (!st)
        st = ss_config_resolve(cfg, &p, err);
    if (!st)
        st = fit_model_run(cfg, o->case_index, pb.drive.n ? &pb.drive : NULL, pb.duration, pb.dt, &pb.trace, err);
    if (!st) {
        fit_window_sample(&pb.win, &pb.trace, lags);
        fit_window_quality(&pb.win, &pb.trace, p.table_speed, q);
    }
    if (!st && series) {
        memset(series, 0, sizeof *series);
        series->n = pb.win.n;
        if (!(series->t = malloc(pb.win.n * sizeof(double))))
            st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        for (size_t i = 0; !st && i < pb.win.n; i++)
            series->t[i] = rec->t[pb.win.i0 + i];
        for (int c = 0; !st && c < SS_CHANNEL_COUNT; c++) {
            if (!pb.win.model[c])
                continue;
            series->measured[c] = pb.win.measured[c];
            series->model[c] = pb.win.model[c];
            pb.win.measured[c] = pb.win.model[c] = NULL; /* now the series' */
        }
        if (st)
            ss_fit_series_free(series);
    }
    problem_free(&pb);
    return st;
}

void ss_fit_series_free(ss_fit_series *s)
{
    if (!s)
        return;
    free(s->t);
    for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
        free(s->measured[c]);
        free(s->model[c]);
    }
    memset(s, 0, sizeof *s);
}

/* The starting points: the first as set up, the others Sobol' points over
 * the bounds (a factor 1/2 to 2 of the first where a side is open). */
static int starting_points(const problem *pb, const ss_gsl_library *gsl, const double *first, int starts,
                           double u[][SS_FIT_MAX_PARAMS], ss_error *err)
{
    for (size_t j = 0; j < pb->p; j++)
        u[0][j] = to_free(&pb->par[j], first[j]);
    if (starts < 2)
        return SS_OK;
    gsl_qrng *q = gsl->qrng_alloc(gsl->qrng_sobol, (unsigned)pb->p);
    if (!q)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    double z[SS_FIT_MAX_PARAMS];
    gsl->qrng_get(q, z); /* the first Sobol' point is the origin: skipped */
    for (int s = 1; s < starts; s++) {
        gsl->qrng_get(q, z);
        for (size_t j = 0; j < pb->p; j++) {
            const parameter *par = &pb->par[j];
            double v = par->kind == BOTH ? par->lo + (0.05 + 0.9 * z[j]) * (par->hi - par->lo)
                                          : first[j] * pow(2.0, 2.0 * z[j] - 1.0);
            if (par->kind == LOWER && !(v > par->lo))
                v = par->lo + (first[j] - par->lo) * pow(2.0, 2.0 * z[j] - 1.0);
            if (par->kind == UPPER && !(v < par->hi))
                v = par->hi - (par->hi - first[j]) * pow(2.0, 2.0 * z[j] - 1.0);
            u[s][j] = to_free(par, v);
        }
    }
    gsl->qrng_free(q);
    return SS_OK;
}

int ss_fit_run(const ss_config *cfg, const ss_record *rec, const ss_fit_options *o, ss_fit_result *out,
               ss_error *err)
{
    memset(out, 0, sizeof *out);
    if (o->n_params == 0)
        return ss_error_set(err, SS_ERR_INPUT, "--fit", "nothing to fit: name keys with --fit KEY[=LO:HI],...");
    if (o->n_params > SS_FIT_MAX_PARAMS)
        return ss_error_set(err, SS_ERR_INPUT, "--fit", "%zu free parameters: at most %d", o->n_params,
                            SS_FIT_MAX_PARAMS);
    if (o->starts < 1 || o->starts > 64 || o->max_iterations < 1)
        return ss_error_set(err, SS_ERR_INPUT, "--starts", "--starts %d: 1 to 64", o->starts);
    const ss_gsl_library *gsl;
    int st = ss_gsl_library_get(&gsl, err);
    if (st)
        return st;
    problem pb;
    if ((st = problem_init(&pb, cfg, rec, o, o->window[0], o->window[1], err))) {
        problem_free(&pb);
        return st;
    }
    pb.gsl = gsl;
    pb.p = o->n_params;
    double first[SS_FIT_MAX_PARAMS];
    int guessed[SS_FIT_MAX_PARAMS] = {0};
    /* one run of the config as given: the start's check and the stuck speed */
    if (!(st = fit_model_run(cfg, o->case_index, pb.drive.n ? &pb.drive : NULL, pb.duration, pb.dt, &pb.trace, err)))
        st = setup_parameters(&pb, cfg, first, guessed, err);
    if (!st && pb.n <= pb.p)
        st = ss_error_set(err, SS_ERR_INPUT, "--window", "%zu residuals for %zu parameters: widen the window", pb.n,
                          pb.p);
    double (*u)[SS_FIT_MAX_PARAMS] = st ? NULL : malloc((size_t)o->starts * sizeof *u);
    if (!st && !u)
        st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    if (!st)
        st = starting_points(&pb, gsl, first, o->starts, u, err);
    if (!st) {
        /* the first start must be a model the config allows; closed-form
         * starts that clash with the fixed keys (mu_S from the record below
         * the config's mu_K) give way to the config's values */
        ss_error e;
        int rs = run_at(&pb, first, &e);
        for (size_t j = 0; rs == SS_ERR_INPUT && j < pb.p; j++)
            if (guessed[j] && config_value(cfg, pb.par[j].key, &first[j])) {
                guessed[j] = 0;
                rs = run_at(&pb, first, &e);
            }
        if (rs) {
            *err = e;
            st = e.status;
        } else {
            for (size_t j = 0; j < pb.p; j++)
                u[0][j] = to_free(&pb.par[j], first[j]);
        }
    }
    gsl_multifit_nlinear_parameters params = gsl->default_parameters();
    params.trs = method_of(gsl, o->method);
    params.scale = gsl->scale_more;
    params.h_df = 1e-6;
    gsl_multifit_nlinear_workspace *w = st ? NULL : gsl->alloc(gsl->trust, &params, pb.n, pb.p);
    if (!st && !w)
        st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the fit");
    double best_cost = INFINITY, best_u[SS_FIT_MAX_PARAMS];
    int best_converged = 0, best_status = 0;
    size_t best_iter = 0;
    for (int s = 0; !st && s < o->starts; s++) {
        double cost = INFINITY;
        int conv = 0, gs = 0;
        if ((st = optimise(&pb, u[s], w, &cost, &conv, &gs, err)))
            break;
        out->starts_run++;
        if (cost < best_cost) {
            best_cost = cost;
            best_converged = conv;
            best_status = gs;
            best_iter = gsl->niter(w);
            const gsl_vector *x = gsl->position(w);
            for (size_t j = 0; j < pb.p; j++)
                best_u[j] = x->data[j * x->stride];
        }
    }
    if (!st && pb.input_errors && best_cost >= 10.0 * 10.0 * (double)pb.n * 0.999)
        st = ss_error_set(err, pb.last_input.status, pb.last_input.key, "%s", pb.last_input.message);
    if (!st) {
        /* the Jacobian and residuals at the best optimum, again (the last
         * start's workspace may hold another) */
        gsl_multifit_nlinear_fdf fdf;
        memset(&fdf, 0, sizeof fdf);
        fdf.f = residual_fn;
        fdf.n = pb.n;
        fdf.p = pb.p;
        fdf.params = &pb;
        gsl_vector *x = gsl->vector_alloc(pb.p);
        if (!x) {
            st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        } else {
            for (size_t j = 0; j < pb.p; j++)
                x->data[j * x->stride] = best_u[j];
            int gs = gsl->init(x, &fdf, w);
            gsl->vector_free(x);
            if (pb.failed)
                st = err->status;
            else if (gs)
                st = ss_error_set(err, SS_ERR_NUMERIC, "--fit", "the optimum's Jacobian: %s", gsl->strerror(gs));
        }
    }
    if (!st) {
        out->n = pb.p;
        for (size_t j = 0; j < pb.p; j++) {
            snprintf(out->key[j], sizeof out->key[j], "%s", pb.par[j].key);
            out->value[j] = to_value(&pb.par[j], best_u[j]);
            out->start[j] = first[j];
        }
        covariance(&pb, gsl, gsl->jac(w), gsl->residual(w), out->value, out);
        out->cost = best_cost;
        out->iterations = best_iter;
        out->converged = best_converged;
        snprintf(out->stop_reason, sizeof out->stop_reason, "%s", gsl->strerror(best_status));
        for (size_t j = 0; j < pb.p; j++)
            if (pb.par[j].lag_channel >= 0)
                out->lag[pb.par[j].lag_channel] = out->value[j];
        /* the fitted config: the best values in a copy of cfg */
        if (!(out->fitted = ss_config_copy(cfg)))
            st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        for (size_t j = 0; !st && j < pb.p; j++)
            if (pb.par[j].lag_channel < 0)
                st = ss_config_set_number(out->fitted, pb.par[j].key, out->value[j], err);
    }
    if (w)
        gsl->free(w);
    free(u);
    if (!st) {
        out->evaluations = pb.runs;
        st = ss_fit_evaluate(out->fitted, rec, o, pb.win.t0, pb.win.t1, out->lag, &out->quality, NULL, err);
    }
    problem_free(&pb);
    if (st)
        ss_fit_result_free(out);
    return st;
}
