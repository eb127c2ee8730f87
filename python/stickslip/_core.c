/*
 * stickslip._core: the CPython extension under the Python package
 * (python/stickslip/__init__.py, docs/python.md). A Config type owning an
 * ss_config, and the computations the CLI's commands make, through the same
 * library calls in the same order (cli/cmd_cycle.c, cmd_params.c,
 * cmd_simulate.c, cmd_critical.c, cmd_map.c), so that every number is the
 * same double as in the CLI's JSON or CSV. Results are built as the CLI's
 * JSON is (the same keys, None where the JSON has null); time histories and
 * maps come back as bytearrays of packed records that the package views
 * as NumPy arrays (no NumPy C API here). Each computation copies the config
 * with the GIL held and runs on the copy with the GIL released. Library
 * errors raise InputError or SolverError with the library's message.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip.h"

#define MAX_ROWS 1e8 /* the CLI's CLI_MAX_ROWS: a time history's bound */

static PyObject *error_base, *input_error, *solver_error;

/* ---- errors ---- */

/* The exception for a library status, with status and key as attributes. */
static PyObject *raise_status(int status, const char *key, const char *message)
{
    PyObject *type = status == SS_ERR_NOMEM                              ? PyExc_MemoryError
                     : status == SS_ERR_INPUT || status == SS_ERR_IO ? input_error
                                                                         : solver_error;
    /* a path in the message may not be UTF-8: such bytes become U+FFFD */
    PyObject *text = PyUnicode_DecodeUTF8(message, (Py_ssize_t)strlen(message), "replace");
    PyObject *exc = text ? PyObject_CallOneArg(type, text) : NULL;
    Py_XDECREF(text);
    if (!exc)
        return NULL;
    if (type != PyExc_MemoryError) {
        PyObject *st = PyLong_FromLong(status), *k = PyUnicode_FromString(key ? key : "");
        if (st && k) {
            PyObject_SetAttrString(exc, "status", st);
            PyObject_SetAttrString(exc, "key", k);
        }
        Py_XDECREF(st);
        Py_XDECREF(k);
    }
    PyErr_SetObject(type, exc);
    Py_DECREF(exc);
    return NULL;
}

static PyObject *raise_error(const ss_error *err)
{
    return raise_status(err->status, err->key, err->message);
}

/* An error of ours (not the library's) in the library's form. */
static void fail(ss_error *err, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    err->status = status;
    err->key[0] = '\0';
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
}

/* "case N (mu_S = ...): message", as the CLI labels a case's error. */
static void fail_case(ss_error *err, const ss_params *p, size_t i, int status)
{
    char label[64], msg[sizeof err->message];
    if (p->friction_from_torques)
        snprintf(label, sizeof label, "T_S = %.6g N m", p->static_torque[i]);
    else
        snprintf(label, sizeof label, "mu_S = %.6g", p->mu_s[i]);
    snprintf(msg, sizeof msg, "%s", err->message);
    fail(err, status, "case %zu (%s): %.250s", i + 1, label, msg);
}

/* ---- dict building: the CLI's JSON values (NaN/Inf as None) ---- */

static int put(PyObject *d, const char *key, PyObject *v)
{
    if (!v)
        return -1;
    int r = PyDict_SetItemString(d, key, v);
    Py_DECREF(v);
    return r;
}

static PyObject *number(double v)
{
    if (!isfinite(v))
        Py_RETURN_NONE;
    return PyFloat_FromDouble(v);
}

static int put_num(PyObject *d, const char *key, double v) { return put(d, key, number(v)); }
static int put_int(PyObject *d, const char *key, long v) { return put(d, key, PyLong_FromLong(v)); }
static int put_bool(PyObject *d, const char *key, int v) { return put(d, key, PyBool_FromLong(v)); }
static int put_str(PyObject *d, const char *key, const char *v) { return put(d, key, PyUnicode_FromString(v)); }
static int put_none(PyObject *d, const char *key)
{
    Py_INCREF(Py_None);
    return put(d, key, Py_None);
}

/* ---- the Config type ---- */

typedef struct {
    PyObject_HEAD ss_config *cfg;
} config_object;

static PyTypeObject config_type;

static int config_init(config_object *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, ":Config", names))
        return -1;
    ss_config_free(&self->cfg);
    self->cfg = ss_config_create();
    if (!self->cfg) {
        PyErr_NoMemory();
        return -1;
    }
    return 0;
}

static void config_dealloc(config_object *self)
{
    ss_config_free(&self->cfg);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static ss_config *config_of(PyObject *o)
{
    if (!PyObject_TypeCheck(o, &config_type)) {
        PyErr_SetString(PyExc_TypeError, "expected a stickslip.Config");
        return NULL;
    }
    ss_config *cfg = ((config_object *)o)->cfg;
    if (!cfg)
        PyErr_SetString(PyExc_ValueError, "Config not initialised");
    return cfg;
}

/* A copy of o's config for a computation without the GIL (NULL: raised). */
static ss_config *config_copy_of(PyObject *o)
{
    ss_config *cfg = config_of(o);
    if (!cfg)
        return NULL;
    ss_config *copy = ss_config_copy(cfg);
    if (!copy)
        PyErr_NoMemory();
    return copy;
}

static PyObject *config_load_paper(config_object *self, PyObject *unused)
{
    (void)unused;
    ss_error err;
    if (ss_config_load_paper(self->cfg, &err))
        return raise_error(&err);
    Py_RETURN_NONE;
}

static PyObject *config_load_file(config_object *self, PyObject *args)
{
    PyObject *path = NULL;
    if (!PyArg_ParseTuple(args, "O&:load_file", PyUnicode_FSConverter, &path))
        return NULL;
    ss_error err;
    int st = ss_config_load_file(self->cfg, PyBytes_AS_STRING(path), &err);
    Py_DECREF(path);
    if (st)
        return raise_error(&err);
    Py_RETURN_NONE;
}

static PyObject *config_load_string(config_object *self, PyObject *args)
{
    const char *text, *name = NULL;
    Py_ssize_t len;
    if (!PyArg_ParseTuple(args, "s#|z:load_string", &text, &len, &name))
        return NULL;
    if ((size_t)len != strlen(text))
        return raise_status(SS_ERR_INPUT, "", "config text: contains a NUL character");
    ss_error err;
    if (ss_config_load_string(self->cfg, text, name, &err))
        return raise_error(&err);
    Py_RETURN_NONE;
}

static PyObject *config_set_text(config_object *self, PyObject *args)
{
    const char *key, *value;
    if (!PyArg_ParseTuple(args, "ss:set_text", &key, &value))
        return NULL;
    ss_error err;
    if (ss_config_set(self->cfg, key, value, &err))
        return raise_error(&err);
    Py_RETURN_NONE;
}

static PyObject *config_set_number(config_object *self, PyObject *args)
{
    const char *key;
    double value;
    if (!PyArg_ParseTuple(args, "sd:set_number", &key, &value))
        return NULL;
    ss_error err;
    if (ss_config_set_number(self->cfg, key, value, &err))
        return raise_error(&err);
    Py_RETURN_NONE;
}

/* The key's kind (enum ss_value_kind) or None for no such key. */
static PyObject *config_kind(PyObject *unused, PyObject *args)
{
    (void)unused;
    const char *key;
    if (!PyArg_ParseTuple(args, "s:kind", &key))
        return NULL;
    const ss_setting *s = ss_setting_find(key);
    if (!s)
        Py_RETURN_NONE;
    return PyLong_FromLong(s->kind);
}

static PyObject *config_number(config_object *self, PyObject *args)
{
    const char *key;
    if (!PyArg_ParseTuple(args, "s:number", &key))
        return NULL;
    double v;
    if (!ss_config_number(self->cfg, key, &v))
        Py_RETURN_NONE;
    return PyFloat_FromDouble(v);
}

static PyObject *config_name_value(config_object *self, PyObject *args)
{
    const char *key;
    if (!PyArg_ParseTuple(args, "s:name_value", &key))
        return NULL;
    const char *v = ss_config_name_value(self->cfg, key);
    if (!v)
        Py_RETURN_NONE;
    return PyUnicode_FromString(v);
}

static PyObject *config_is_set(config_object *self, PyObject *args)
{
    const char *key;
    if (!PyArg_ParseTuple(args, "s:is_set", &key))
        return NULL;
    return PyBool_FromLong(ss_config_is_set(self->cfg, key));
}

static PyObject *config_to_ini(config_object *self, PyObject *unused)
{
    (void)unused;
    char *text = NULL;
    ss_error err;
    if (ss_config_format_ini(self->cfg, &text, &err))
        return raise_error(&err);
    PyObject *s = PyUnicode_FromString(text);
    free(text);
    return s;
}

/* copy.copy / copy.deepcopy and Config.copy(): an independent config of the same type. */
static PyObject *config_copy(config_object *self, PyObject *unused)
{
    (void)unused;
    PyObject *o = PyObject_CallNoArgs((PyObject *)Py_TYPE(self));
    if (!o)
        return NULL;
    ss_config *copy = ss_config_copy(self->cfg);
    if (!copy) {
        Py_DECREF(o);
        return PyErr_NoMemory();
    }
    ss_config_free(&((config_object *)o)->cfg);
    ((config_object *)o)->cfg = copy;
    return o;
}

static PyObject *config_deepcopy(config_object *self, PyObject *memo)
{
    (void)memo;
    return config_copy(self, NULL);
}

/* ---- params (cli/cmd_params.c, cli/lumped.c, cli/distributed.c: JSON) ---- */

typedef struct params_work {
    ss_params p;
    int have_chain, have_facts;
    ss_chain *chain;
    ss_dstring_facts facts;
    size_t n_sections;
    ss_section sec[SS_MAX_SECTIONS];
    char name[SS_MAX_SECTIONS][SS_MAX_TEXT];
    double w[3];
    size_t nw;
} params_work;

static int params_compute(const ss_config *cfg, params_work *pw, ss_error *err)
{
    if (ss_config_resolve(cfg, &pw->p, err))
        return err->status;
    if (pw->p.string_model == SS_STRING_LUMPED) {
        if (ss_config_chain(cfg, 0, &pw->chain, err))
            return err->status;
        pw->have_chain = 1;
        ss_error e2;
        pw->w[0] = pw->w[1] = pw->w[2] = NAN;
        if (ss_chain_natural_frequencies(pw->chain, SS_END_FIXED, SS_END_FREE, pw->w, 3, &pw->nw, &e2))
            pw->nw = 0;
    } else if (pw->p.string_model == SS_STRING_DISTRIBUTED) {
        if (ss_config_dstring_facts(cfg, 0, &pw->facts, err))
            return err->status;
        pw->have_facts = 1;
    }
    pw->n_sections = 0;
    for (size_t i = 0; i < pw->p.n_sections && i < SS_MAX_SECTIONS; i++) {
        ss_error e2;
        if (ss_config_section_at(cfg, i, &pw->sec[i], pw->name[i], sizeof pw->name[i], &e2) == SS_OK)
            pw->n_sections = i + 1;
    }
    return 0;
}

static const char *drive_name(int mode)
{
    const char *name = ss_drive_mode_name(mode);
    return name ? name : "speed";
}

static int lumped_params(PyObject *root, const params_work *pw)
{
    const ss_chain *ch = pw->chain;
    PyObject *o = PyDict_New();
    if (!o || PyDict_SetItemString(root, "lumped", o)) {
        Py_XDECREF(o);
        return -1;
    }
    Py_DECREF(o); /* root holds it */
    int measured = ch->drive.mode == SS_DRIVE_SPEED && ch->drive.profile;
    int r = put_int(o, "nodes", (long)ch->nodes) ||
            put_str(o, "drive_mode", measured ? "measured" : drive_name(ch->drive.mode));
    if (!r && ch->drive.profile && ch->drive.mode != SS_DRIVE_TORQUE)
        r = put_int(o, "drive_speed_points", (long)ch->drive.profile->n) ||
            put_num(o, "drive_speed_duration_s", ch->drive.profile->t[ch->drive.profile->n - 1]);
    r = r || put_num(o, "drive_inertia_kg_m2", ch->drive.mode == SS_DRIVE_SPEED ? NAN : ch->inertia[0]) ||
        put_num(o, "drive_kp_Nms_per_rad", ss_drive_is_pi(&ch->drive) ? ch->drive.kp : NAN) ||
        put_num(o, "drive_ki_Nm_per_rad", ss_drive_is_pi(&ch->drive) ? ch->drive.ki : NAN);
    if (!r && ch->drive.mode == SS_DRIVE_ZTORQUE) {
        const ss_ztorque *z = &ch->drive.ztorque;
        r = put_num(o, "ztorque_gain", z->gain) || put_num(o, "ztorque_highpass_s", z->highpass) ||
            put_num(o, "ztorque_lowpass_s", z->lowpass) || put_num(o, "ztorque_impedance_Nms_per_rad", z->impedance);
    }
    r = r || put_num(o, "drive_torque_limit_Nm", ch->drive.torque_limit > 0.0 ? ch->drive.torque_limit : NAN) ||
        put_num(o, "drive_power_limit_W", ch->drive.power_limit > 0.0 ? ch->drive.power_limit : NAN) ||
        put_num(o, "drive_torque_Nm", ch->drive.mode == SS_DRIVE_TORQUE ? ch->drive.torque : NAN) ||
        put_num(o, "bit_inertia_kg_m2", ch->inertia[ch->nodes - 1]) ||
        put_str(o, "friction_law", ss_friction_law_of(&ch->friction)->name);
    if (!r && ss_friction_law_of(&ch->friction) == &ss_friction_lugre)
        r = put_num(o, "lugre_stiffness_Nm_per_rad", ch->friction.bristle_stiffness) ||
            put_num(o, "lugre_damping_Nms_per_rad", ch->friction.bristle_damping) ||
            put_num(o, "lugre_viscous_Nms_per_rad", ch->friction.viscous) ||
            put_num(o, "stribeck_exponent", ch->friction.stribeck_exponent) ||
            put_num(o, "stick_speed_rad_s", ch->friction.stick_speed);
    if (r)
        return -1;
    PyObject *f = PyList_New(0);
    for (size_t i = 0; f && i < pw->nw; i++) {
        PyObject *v = number(pw->w[i]);
        if (!v || PyList_Append(f, v)) {
            Py_XDECREF(v);
            Py_CLEAR(f);
            break;
        }
        Py_DECREF(v);
    }
    return put(o, "natural_frequencies_rad_s", f);
}

static int distributed_params(PyObject *root, const ss_dstring_facts *f)
{
    PyObject *o = PyDict_New();
    if (!o || PyDict_SetItemString(root, "distributed", o)) {
        Py_XDECREF(o);
        return -1;
    }
    Py_DECREF(o);
    return put_int(o, "nodes", (long)f->nodes) || put_num(o, "step_s", f->step) ||
           put_num(o, "cell_min_m", f->cell_min) || put_num(o, "cell_max_m", f->cell_max) ||
           put_num(o, "travel_time_rounding", f->travel_rounding) ||
           put_int(o, "travel_time_rounding_section", (long)f->travel_rounding_section) ||
           put_num(o, "length_m", f->length) || put_num(o, "breakoff_torque_Nm", f->breakoff_torque) ||
           put_num(o, "rotating_torque_Nm", f->kinetic_torque) || put_num(o, "breakoff_twist_rad", f->breakoff_twist) ||
           put_num(o, "torque_swing_Nm", f->torque_swing) || put_num(o, "period_s", f->period) ||
           put_num(o, "period_uniform_s", f->period_uniform) || put_num(o, "drive_kp_Nms_per_rad", f->kp) ||
           put_num(o, "drive_ki_Nm_per_rad", f->ki);
}

static PyObject *params_dict(const params_work *pw)
{
    const ss_params *p = &pw->p;
    PyObject *o = PyDict_New();
    if (!o)
        return NULL;
    int r = put_num(o, "inertia_kg_m2", p->inertia) || put_num(o, "stiffness_Nm_per_rad", p->stiffness) ||
            put_num(o, "damping_Nms_per_rad", p->damping) || put_num(o, "natural_frequency_rad_s", p->natural_frequency) ||
            put_num(o, "damping_ratio", p->damping_ratio) || put_num(o, "effective_radius_m", p->effective_radius) ||
            put_num(o, "table_speed_rad_s", p->table_speed) || put_num(o, "kinetic_torque_Nm", p->kinetic_torque);
    PyObject *ts = r ? NULL : PyList_New((Py_ssize_t)p->n_cases);
    for (size_t i = 0; ts && i < p->n_cases; i++) {
        PyObject *v = number(p->static_torque[i]);
        if (!v)
            Py_CLEAR(ts);
        else
            PyList_SET_ITEM(ts, (Py_ssize_t)i, v);
    }
    r = r || put(o, "static_torque_Nm", ts) || put_str(o, "damping_model", p->model->name) ||
        put_int(o, "sections", (long)p->n_sections);
    PyObject *list = r ? NULL : PyList_New(0);
    for (size_t i = 0; list && i < pw->n_sections; i++) {
        const ss_section *s = &pw->sec[i];
        PyObject *d = PyDict_New();
        if (!d || put_str(d, "name", pw->name[i]) || put_num(d, "length_m", s->length) || put_num(d, "od_m", s->od) ||
            put_num(d, "id_m", s->id) || put_num(d, "density_kg_m3", s->density) ||
            put_num(d, "shear_modulus_Pa", s->shear_modulus) || PyList_Append(list, d))
            Py_CLEAR(list);
        Py_XDECREF(d);
    }
    r = r || put(o, "section_list", list);
    if (!r && pw->have_chain)
        r = lumped_params(o, pw);
    if (!r && pw->have_facts)
        r = distributed_params(o, &pw->facts);
    if (r)
        Py_CLEAR(o);
    return o;
}

static PyObject *core_params(PyObject *unused, PyObject *arg)
{
    (void)unused;
    ss_config *cfg = config_copy_of(arg);
    if (!cfg)
        return NULL;
    params_work *pw = calloc(1, sizeof *pw);
    if (!pw) {
        ss_config_free(&cfg);
        return PyErr_NoMemory();
    }
    ss_error err;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = params_compute(cfg, pw, &err);
    Py_END_ALLOW_THREADS
    PyObject *out = st ? raise_error(&err) : params_dict(pw);
    ss_chain_free(&pw->chain);
    free(pw);
    ss_config_free(&cfg);
    return out;
}

/* ---- cycle (cli/cmd_cycle.c, cli/lumped.c: JSON) ---- */

typedef struct cycle_work {
    ss_params p;
    int kind; /* 0 pendulum, 1 verdicts, 2 window */
    double duration, settle;
    ss_chain_verdict_options vo;
    ss_cycle cycles[SS_MAX_CASES];
    ss_chain_verdict verdicts[SS_MAX_CASES];
    ss_chain_cycle windows[SS_MAX_CASES];
} cycle_work;

static int cycle_compute(ss_config *cfg, cycle_work *w, ss_error *err)
{
    ss_params *p = &w->p;
    if (ss_config_resolve(cfg, p, err))
        return err->status;
    if (p->string_model == SS_STRING_PENDULUM) {
        if (!isnan(w->duration) || !isnan(w->settle)) {
            fail(err, SS_ERR_INPUT, "cycle: %s is for the lumped string (string.model = lumped); the pendulum's "
                 "cycle is exact from the breakaway", !isnan(w->duration) ? "duration" : "settle");
            return err->status;
        }
        w->kind = 0;
        for (size_t i = 0; i < p->n_cases; i++) {
            ss_system sys = ss_params_system(p, i);
            if (ss_cycle_analyse(&sys, 0, &w->cycles[i], err)) {
                fail_case(err, p, i, err->status);
                return err->status;
            }
        }
        return 0;
    }
    if (isnan(w->duration) && isnan(w->settle) && !ss_config_chain_windowed(cfg)) {
        w->kind = 1;
        for (size_t i = 0; i < p->n_cases; i++) {
            int st = ss_config_verdict(cfg, i, &w->verdicts[i], err);
            if (st) {
                if (!(st == SS_ERR_INPUT && err->key[0]))
                    fail_case(err, p, i, st == SS_ERR_INPUT ? SS_ERR_INPUT : err->status);
                return err->status;
            }
        }
        ss_chain_verdict_options vo = {SS_VERDICT_MAX_DURATION, SS_VERDICT_TOLERANCE, SS_VERDICT_K_MAX};
        ss_error e2;
        ss_config_verdict_options(cfg, &vo, &e2);
        w->vo = vo;
        return 0;
    }
    /* a fixed window: duration and settle over run.duration and run.settle (cli/cmd_cycle.c) */
    w->kind = 2;
    double d = 60.0, s = 30.0;
    ss_config_number(cfg, "run.duration", &d);
    ss_config_number(cfg, "run.settle", &s);
    if (isnan(w->settle) && !isnan(w->duration) && s >= w->duration)
        w->settle = 0.5 * w->duration;
    if (isnan(w->duration))
        w->duration = d;
    if (isnan(w->settle))
        w->settle = s;
    if (!(w->duration > 0.0 && w->duration <= 1e7)) {
        fail(err, SS_ERR_INPUT, "duration %g: must be > 0 and at most 1e7 (s)", w->duration);
        return err->status;
    }
    if (!(w->settle >= 0.0 && w->settle < w->duration)) {
        fail(err, SS_ERR_INPUT, "settle %g: must be >= 0 and below the run's duration %g (s)", w->settle, w->duration);
        return err->status;
    }
    if (ss_config_set_number(cfg, "run.duration", w->duration, err) || ss_config_set_number(cfg, "run.settle", w->settle, err))
        return err->status;
    for (size_t i = 0; i < p->n_cases; i++) {
        int st = p->string_model == SS_STRING_DISTRIBUTED ? ss_config_dstring_cycle(cfg, i, &w->windows[i], err)
                                                          : ss_config_chain_cycle(cfg, i, &w->windows[i], err);
        if (st) {
            fail_case(err, p, i, st == SS_ERR_INPUT ? SS_ERR_INPUT : err->status);
            return err->status;
        }
    }
    return 0;
}

static const char *method_name(int method)
{
    return method == SS_METHOD_EXACT ? "exact" : method == SS_METHOD_CVODE ? "cvode" : "auto";
}

static int case_fields(PyObject *o, const ss_params *p, size_t i, int method, double exact_until, int distributed)
{
    int r = put_num(o, "mu_s", p->mu_s[i]) || put_num(o, "mu_k", p->mu_k) ||
            put_num(o, "static_torque_Nm", p->static_torque[i]) || put_num(o, "kinetic_torque_Nm", p->kinetic_torque);
    if (!r && !distributed)
        r = put_str(o, "method", method_name(method)) || put_num(o, "exact_until_s", exact_until > 0.0 ? exact_until : NAN);
    return r;
}

static int stats_fields(PyObject *o, const ss_chain_cycle *cy)
{
    return put_num(o, "period_s", cy->period) || put_num(o, "period_spread_s", cy->period_spread) ||
           put_num(o, "stick_fraction", cy->stick_fraction) || put_num(o, "bit_speed_min_rad_s", cy->bit_speed_min) ||
           put_num(o, "bit_speed_max_rad_s", cy->bit_speed_max) || put_num(o, "bit_speed_mean_rad_s", cy->bit_speed_mean) ||
           put_num(o, "surface_torque_min_Nm", cy->surface_torque_min) ||
           put_num(o, "surface_torque_max_Nm", cy->surface_torque_max) ||
           put_num(o, "surface_torque_mean_Nm", cy->surface_torque_mean) || put_num(o, "ssi_speed", cy->ssi_speed) ||
           put_num(o, "ssi_torque", cy->ssi_torque);
}

static int verdict_fields(PyObject *o, const ss_chain_verdict *y)
{
    int r = put_str(o, "verdict", ss_verdict_name(y->verdict));
    if (!r && y->verdict == SS_VERDICT_UNDECIDED)
        r = put_none(o, "stick_slip");
    else if (!r)
        r = put_bool(o, "stick_slip", y->verdict == SS_VERDICT_STICK_SLIP || y->verdict == SS_VERDICT_IRREGULAR);
    r = r || put_bool(o, "stuck", y->verdict == SS_VERDICT_STUCK) ||
        put_int(o, "cycle_breakaways", y->cycle_breakaways) || put_num(o, "verdict_time_s", y->time) ||
        put_num(o, "cycle_tolerance", y->tolerance) || put_num(o, "contraction", y->contraction) ||
        put_num(o, "window_start_s", y->window_start) || put_num(o, "window_end_s", y->window_end) ||
        put_int(o, "breakaways", y->breakaways);
    if (!r && y->settling_k > 0)
        r = put_int(o, "settling_breakaways", y->settling_k) || put_num(o, "settling_bound", y->settling_bound) ||
            put_num(o, "settling_contraction", y->settling_contraction) ||
            put_num(o, "settling_more_time_s", y->settling_more_time);
    return r || stats_fields(o, &y->stats);
}

static PyObject *cycle_dict(const cycle_work *w)
{
    const ss_params *p = &w->p;
    int distributed = p->string_model == SS_STRING_DISTRIBUTED;
    PyObject *root = PyDict_New(), *cases = PyList_New(0);
    int r = !root || !cases;
    if (!r && w->kind == 1)
        r = put_str(root, "model", distributed ? "distributed" : "lumped") ||
            (!distributed && put_int(root, "nodes", (long)p->nodes)) || put_str(root, "measure", "verdict") ||
            put_num(root, "max_duration_s", w->vo.max_duration) || put_num(root, "tolerance", w->vo.tolerance) ||
            put_num(root, "k_max", w->vo.k_max);
    else if (!r && w->kind == 2)
        r = put_str(root, "model", distributed ? "distributed" : "lumped") ||
            (!distributed && put_int(root, "nodes", (long)p->nodes)) || put_num(root, "duration_s", w->duration) ||
            put_num(root, "settle_s", w->settle) || put_str(root, "measure", "window");
    for (size_t i = 0; !r && i < p->n_cases; i++) {
        PyObject *o = PyDict_New();
        if (!o) {
            r = 1;
            break;
        }
        if (w->kind == 0) {
            const ss_cycle *cy = &w->cycles[i];
            r = put_num(o, "mu_s", p->mu_s[i]) || put_num(o, "mu_k", p->mu_k) ||
                put_num(o, "static_torque_Nm", p->static_torque[i]) || put_num(o, "kinetic_torque_Nm", p->kinetic_torque) ||
                put_bool(o, "stick_slip", cy->stick_slip) || put_num(o, "slip_time_s", cy->slip_time) ||
                put_num(o, "stick_time_s", cy->stick_time) || put_num(o, "period_s", cy->period) ||
                put_num(o, "peak_bit_speed_rad_s", cy->peak_bit_speed) || put_num(o, "theta_rel_min_rad", cy->theta_min) ||
                put_num(o, "theta_rel_max_rad", cy->theta_max) || put_num(o, "drive_torque_min_Nm", cy->torque_min) ||
                put_num(o, "drive_torque_max_Nm", cy->torque_max) || put_num(o, "steady_twist_rad", cy->steady_twist);
        } else if (w->kind == 1) {
            const ss_chain_verdict *y = &w->verdicts[i];
            r = case_fields(o, p, i, y->method, y->exact_until, distributed) || verdict_fields(o, y);
        } else {
            const ss_chain_cycle *y = &w->windows[i];
            r = case_fields(o, p, i, y->method, y->exact_until, distributed) || put_bool(o, "stick_slip", y->stick_slip) ||
                put_bool(o, "stuck", y->stuck) || put_int(o, "breakaways", y->breakaways) || stats_fields(o, y);
        }
        r = r || PyList_Append(cases, o);
        Py_DECREF(o);
    }
    if (!r) {
        r = PyDict_SetItemString(root, "cases", cases);
        if (!r && w->kind == 0)
            r = put_str(root, "damping_model", p->model->name);
    }
    Py_XDECREF(cases);
    if (r)
        Py_CLEAR(root);
    return root;
}

static PyObject *core_cycle(PyObject *unused, PyObject *args)
{
    (void)unused;
    PyObject *c;
    double duration = NAN, settle = NAN;
    if (!PyArg_ParseTuple(args, "O|dd:cycle", &c, &duration, &settle))
        return NULL;
    ss_config *cfg = config_copy_of(c);
    if (!cfg)
        return NULL;
    cycle_work *w = calloc(1, sizeof *w);
    if (!w) {
        ss_config_free(&cfg);
        return PyErr_NoMemory();
    }
    w->duration = duration;
    w->settle = settle;
    ss_error err;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = cycle_compute(cfg, w, &err);
    Py_END_ALLOW_THREADS
    PyObject *out = st ? raise_error(&err) : cycle_dict(w);
    free(w);
    ss_config_free(&cfg);
    return out;
}

/* ---- simulate (cli/cmd_simulate.c, cli/history.c, cli/lumped.c, cli/distributed.c) ---- */

/* Packed records: ncols doubles then the phase as one signed byte. */
typedef struct rows {
    size_t ncols, record, n, cap;
    unsigned char *data;
    const ss_drive *drive; /* the string models' set point */
    int oom;
} rows;

static unsigned char *rows_next(rows *r)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 4096;
        unsigned char *d = realloc(r->data, cap * r->record);
        if (!d) {
            r->oom = 1;
            return NULL;
        }
        r->data = d;
        r->cap = cap;
    }
    return r->data + r->record * r->n++;
}

static void rows_put(unsigned char *at, const double *v, size_t n, int phase)
{
    memcpy(at, v, n * sizeof *v);
    at[n * sizeof *v] = (unsigned char)(signed char)phase;
}

static int pendulum_row(void *user, const ss_sample *s)
{
    rows *r = user;
    unsigned char *at = rows_next(r);
    if (!at)
        return 1;
    const double v[6] = {s->t, s->theta_rel, s->omega_rel, s->bit_speed, s->drive_torque, s->friction_torque};
    rows_put(at, v, 6, s->phase);
    return 0;
}

static int chain_row(void *user, const ss_chain_sample *s)
{
    rows *r = user;
    unsigned char *at = rows_next(r);
    if (!at)
        return 1;
    double set = r->drive ? ss_drive_set_point(r->drive, s->t) : NAN;
    const double v[10] = {s->t, s->bit_angle, s->bit_speed, s->bit_torque, s->friction_torque, s->drive_speed,
                          set, s->drive_torque, s->surface_torque, s->twist};
    rows_put(at, v, 10, s->phase);
    return 0;
}

typedef struct simulate_args {
    double duration, dt, cycles;
    long which;
    const char *start;
    int model; /* out: the string model */
} simulate_args;

static int simulate_pendulum(const ss_params *p, const simulate_args *a, rows *r, ss_error *err)
{
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    if (strcmp(a->start, "paper") == 0) {
        opts.start.kind = SS_START_PAPER;
    } else if (strcmp(a->start, "rest") == 0) {
        opts.start.kind = SS_START_REST;
    } else if (strcmp(a->start, "state") == 0) {
        opts.start.kind = SS_START_STATE;
        if (isnan(p->start_theta_rel) || isnan(p->start_bit_speed)) {
            fail(err, SS_ERR_INPUT, "start state needs start.%s", isnan(p->start_theta_rel) ? "theta_rel (rad)" : "bit_speed (rad/s)");
            return err->status;
        }
        opts.start.theta_rel = p->start_theta_rel;
        opts.start.bit_speed = p->start_bit_speed;
    } else {
        fail(err, SS_ERR_INPUT, "start '%.40s': must be paper, rest or state", a->start);
        return err->status;
    }
    opts.duration = a->duration;
    opts.dt = a->dt;
    opts.cycles = (long)a->cycles;
    double grid = isfinite(a->duration) ? floor(a->duration / a->dt) + 1.0 : 0.0;
    if (grid > MAX_ROWS) {
        fail(err, SS_ERR_INPUT, "duration %g with dt %g would give %.3g rows (more than %.0e)", a->duration, a->dt, grid, MAX_ROWS);
        return err->status;
    }
    ss_system sys = ss_params_system(p, (size_t)a->which);
    if (opts.cycles > 0 && isinf(a->duration)) {
        ss_cycle cy;
        if (ss_cycle_analyse(&sys, 0, &cy, err))
            return err->status;
        if (!cy.stick_slip) {
            fail(err, SS_ERR_INPUT, "cycles %g: case %ld never sticks (it settles to steady sliding), so its cycles never "
                 "end; give duration", a->cycles, a->which);
            return err->status;
        }
        double estimate = a->cycles * (cy.period / a->dt + 2.0 * cy.phases);
        if (estimate > MAX_ROWS) {
            fail(err, SS_ERR_INPUT, "cycles %g of %.4g s with dt %g would give about %.3g rows (more than %.0e)", a->cycles, cy.period,
                 a->dt, estimate, MAX_ROWS);
            return err->status;
        }
    }
    ss_run_summary sum;
    int rs = ss_trajectory_run(&sys, &opts, pendulum_row, r, &sum, err);
    if (rs == SS_STEADY_SLIDING) {
        fail(err, SS_ERR_INPUT, "the bit settles to steady sliding at t = %g s, so the cycles never end; give duration",
             sum.steady_from);
        return err->status;
    }
    return rs < 0 ? rs : 0;
}

static int simulate_compute(ss_config *cfg, simulate_args *a, rows *r, ss_error *err)
{
    ss_params p;
    if (!(a->cycles >= 0.0 && a->cycles <= 1e12 && a->cycles == floor(a->cycles))) {
        fail(err, SS_ERR_INPUT, "cycles %g: must be a whole number >= 0", a->cycles);
        return err->status;
    }
    if (isnan(a->duration))
        a->duration = a->cycles > 0.0 ? INFINITY : 20.0;
    if (!(a->duration > 0.0) || !(a->dt > 0.0) || a->dt > a->duration) {
        if (!(a->duration > 0.0))
            fail(err, SS_ERR_INPUT, "duration %g: must be > 0 (s)", a->duration);
        else if (!(a->dt > 0.0))
            fail(err, SS_ERR_INPUT, "dt %g: must be > 0 (s)", a->dt);
        else
            fail(err, SS_ERR_INPUT, "dt %g is larger than duration %g", a->dt, a->duration);
        return err->status;
    }
    if (ss_config_resolve(cfg, &p, err))
        return err->status;
    a->model = p.string_model;
    if (!(a->which >= 0 && (size_t)a->which < p.n_cases)) {
        fail(err, SS_ERR_INPUT, "case %ld: must be a whole number from 0 to %zu (friction cases)", a->which, p.n_cases - 1);
        return err->status;
    }
    if (p.string_model == SS_STRING_PENDULUM) {
        r->ncols = 6;
        r->record = 6 * sizeof(double) + 1;
        return simulate_pendulum(&p, a, r, err);
    }
    r->ncols = 10;
    r->record = 10 * sizeof(double) + 1;
    const char *what = p.string_model == SS_STRING_LUMPED ? "lumped" : "distributed";
    if (a->cycles > 0.0) {
        fail(err, SS_ERR_INPUT, "cycles: the %s string runs for duration", what);
        return err->status;
    }
    if (strcmp(a->start, "rest") != 0 && strcmp(a->start, "paper") != 0) {
        fail(err, SS_ERR_INPUT, "start %.40s: the %s string starts at rest (start='rest')", a->start, what);
        return err->status;
    }
    if (isinf(a->duration))
        a->duration = 20.0;
    int rs;
    if (p.string_model == SS_STRING_LUMPED) {
        if (floor(a->duration / a->dt) + 1.0 > MAX_ROWS) {
            fail(err, SS_ERR_INPUT, "duration %g with dt %g would give %.3g rows (more than %.0e)", a->duration, a->dt,
                 floor(a->duration / a->dt) + 1.0, MAX_ROWS);
            return err->status;
        }
        ss_chain_options o;
        if (ss_config_solver(cfg, a->duration, a->dt, &o, err))
            return err->status;
        ss_chain *ch = NULL;
        if (ss_config_chain(cfg, (size_t)a->which, &ch, err))
            return err->status;
        r->drive = &ch->drive;
        rs = ss_chain_options_check(ch, &o, err);
        if (!rs)
            rs = ss_chain_run(ch, &o, chain_row, r, NULL, err);
        r->drive = NULL;
        ss_chain_free(&ch);
    } else {
        ss_dstring *s = NULL;
        if (ss_config_dstring(cfg, (size_t)a->which, a->dt, &s, err))
            return err->status;
        long every = (long)llround(a->dt / s->step);
        ss_dstring_options o = {a->duration, every < 1 ? 1 : every};
        double step = (double)o.sample_every * s->step;
        if (floor(a->duration / step) + 1.0 > MAX_ROWS) {
            fail(err, SS_ERR_INPUT, "duration %g with samples every %g s would give %.3g rows (more than %.0e)",
                 a->duration, step, floor(a->duration / step) + 1.0, MAX_ROWS);
            ss_dstring_free(&s);
            return err->status;
        }
        r->drive = &s->drive;
        rs = ss_dstring_run(s, &o, chain_row, r, NULL, NULL, NULL, err);
        r->drive = NULL;
        ss_dstring_free(&s);
    }
    return rs < 0 ? rs : 0;
}

static PyObject *core_simulate(PyObject *unused, PyObject *args)
{
    (void)unused;
    PyObject *c;
    simulate_args a = {NAN, 1e-3, 0.0, 0, "paper", 0};
    if (!PyArg_ParseTuple(args, "Oddlds:simulate", &c, &a.duration, &a.dt, &a.which, &a.cycles, &a.start))
        return NULL;
    ss_config *cfg = config_copy_of(c);
    if (!cfg)
        return NULL;
    rows r;
    memset(&r, 0, sizeof r);
    ss_error err;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = simulate_compute(cfg, &a, &r, &err);
    Py_END_ALLOW_THREADS
    ss_config_free(&cfg);
    PyObject *out = NULL;
    if (r.oom)
        PyErr_NoMemory();
    else if (st)
        raise_error(&err);
    else {
        PyObject *buf = PyByteArray_FromStringAndSize((const char *)r.data, (Py_ssize_t)(r.n * r.record));
        if (buf)
            out = Py_BuildValue("(iN)", a.model, buf);
    }
    free(r.data);
    return out;
}

/* ---- critical (cli/cmd_critical.c: JSON) ---- */

typedef struct critical_args {
    char key[128];
    int have_key;
    double lo, hi; /* NAN: the default range */
    double points; /* NAN: the default */
    long which;
    /* out */
    ss_params p;
    double delta_torque;
    ss_param_boundary *found;
    int n, at_lo;
} critical_args;

#define LUMPED_POINTS 41
#define LUMPED_FACTOR 10.0

static int critical_param(const ss_config *cfg, critical_args *a, ss_error *err)
{
    const ss_setting *s = ss_setting_find(a->key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0) {
        fail(err, SS_ERR_INPUT, "param '%.60s': must be a numeric key of the model (see stickslip keys)", a->key);
        return err->status;
    }
    if (!isnan(a->points) && !(a->points >= 2 && a->points <= 1e6 && a->points == floor(a->points))) {
        fail(err, SS_ERR_INPUT, "points %g: must be a whole number from 2 to 1e6", a->points);
        return err->status;
    }
    if (ss_config_resolve(cfg, &a->p, err))
        return err->status;
    int lumped = a->p.string_model != SS_STRING_PENDULUM;
    if (isnan(a->points))
        a->points = lumped ? LUMPED_POINTS : 601;
    double decades = lumped ? LUMPED_FACTOR : 1000.0;
    if (!(a->which >= 0 && (size_t)a->which < a->p.n_cases)) {
        fail(err, SS_ERR_INPUT, "case %ld: must be a whole number from 0 to %zu", a->which, a->p.n_cases - 1);
        return err->status;
    }
    ss_param_scan scan = {0.0, 0.0, (int)a->points, 0, (size_t)a->which, NULL, NULL};
    if (!isnan(a->lo) || !isnan(a->hi)) {
        if (!(a->lo < a->hi)) {
            fail(err, SS_ERR_INPUT, "range %g:%g: LO must be below HI", a->lo, a->hi);
            return err->status;
        }
        scan.lo = a->lo;
        scan.hi = a->hi;
        scan.log_spacing = scan.lo > 0.0;
    } else {
        double v0 = 0.0;
        if (!ss_config_number(cfg, a->key, &v0)) {
            fail(err, SS_ERR_INPUT, "param %s: the key has no value in this configuration; give range=(LO, HI)", a->key);
            return err->status;
        } else if (v0 > 0.0) {
            scan.lo = v0 / decades;
            scan.hi = v0 * decades;
            scan.log_spacing = 1;
        } else {
            scan.lo = 0.0;
            scan.hi = 1.0;
        }
    }
    a->found = malloc((size_t)scan.points * sizeof *a->found);
    if (!a->found) {
        fail(err, SS_ERR_NOMEM, "critical: out of memory");
        return err->status;
    }
    if (ss_param_boundaries(cfg, a->key, &scan, a->found, scan.points, &a->n, &a->at_lo, err)) {
        char msg[sizeof err->message];
        snprintf(msg, sizeof msg, "%s", err->message);
        fail(err, SS_ERR_INPUT, "critical: %.300s", msg);
        return err->status;
    }
    return 0;
}

static int critical_compute(const ss_config *cfg, critical_args *a, ss_error *err)
{
    if (a->have_key)
        return critical_param(cfg, a, err);
    ss_params *p = &a->p;
    if (ss_config_resolve(cfg, p, err))
        return err->status;
    if (p->string_model == SS_STRING_DISTRIBUTED) {
        fail(err, SS_ERR_INPUT, "critical: the distributed string has no closed-form criterion; give param=KEY "
             "(e.g. contact.mu_s or drive.rpm), each point a window of run.duration");
        return err->status;
    }
    if (p->string_model == SS_STRING_LUMPED) {
        /* the CLI's scan from the kinetic friction up: its range as the text it parses */
        char lo[40], hi[40];
        double klo = p->friction_from_torques ? p->kinetic_torque : p->mu_k;
        double khi = p->friction_from_torques ? p->kinetic_torque + fmax(p->kinetic_torque, 1.0) * 2.0
                                              : p->mu_k + fmax(p->mu_k, 0.5) * 2.0;
        snprintf(lo, sizeof lo, "%.17g", klo);
        snprintf(hi, sizeof hi, "%.17g", khi);
        ss_number_parse(lo, &a->lo, err);
        ss_number_parse(hi, &a->hi, err);
        snprintf(a->key, sizeof a->key, "%s", p->friction_from_torques ? "friction.static_torque" : "friction.mu_s");
        a->have_key = 1;
        a->points = LUMPED_POINTS;
        a->which = 0;
        return critical_param(cfg, a, err);
    }
    ss_system sys = ss_params_system(p, 0);
    if (ss_critical_torque_difference(&sys, &a->delta_torque, err)) {
        char msg[sizeof err->message];
        snprintf(msg, sizeof msg, "%s", err->message);
        fail(err, SS_ERR_INPUT, "critical: %.300s", msg);
        return err->status;
    }
    return 0;
}

static PyObject *critical_result(const critical_args *a)
{
    if (!a->have_key) {
        const ss_params *p = &a->p;
        double dt = a->delta_torque;
        double arm = p->friction_from_torques ? NAN : p->wob * p->effective_radius;
        double dmu = dt / arm;
        PyObject *o = PyDict_New();
        if (!o || put_num(o, "delta_mu", dmu) || put_num(o, "mu_s", p->mu_k + dmu) ||
            put_num(o, "delta_torque_Nm", dt) || put_num(o, "static_torque_Nm", p->kinetic_torque + dt) ||
            put_bool(o, "stick_slip_possible", isfinite(dt)) || put_str(o, "damping_model", p->model->name))
            Py_CLEAR(o);
        return o;
    }
    PyObject *list = PyList_New(0);
    for (int i = 0; list && (i < a->n || (a->n == 0 && i == 0)); i++) {
        PyObject *o = PyDict_New();
        int r = !o || put_str(o, "param", a->key);
        if (!r && a->n == 0) {
            r = put_none(o, "value") || put_none(o, "stick_slip_above") || put_bool(o, "stick_slip", a->at_lo == 1);
        } else if (!r && a->found[i].kind) {
            r = put_num(o, "value", a->found[i].value) ||
                put_str(o, "verdict", a->found[i].kind == SS_STICKS_UNDECIDED ? "undecided" : "irregular");
        } else if (!r) {
            r = put_num(o, "value", a->found[i].value) || put_bool(o, "stick_slip_above", a->found[i].stick_slip_above);
        }
        if (r || PyList_Append(list, o))
            Py_CLEAR(list);
        Py_XDECREF(o);
    }
    return list;
}

static PyObject *core_critical(PyObject *unused, PyObject *args)
{
    (void)unused;
    PyObject *c;
    const char *key = NULL;
    critical_args *a = calloc(1, sizeof *a);
    if (!a)
        return PyErr_NoMemory();
    a->lo = a->hi = a->points = NAN;
    if (!PyArg_ParseTuple(args, "Ozdddl:critical", &c, &key, &a->lo, &a->hi, &a->points, &a->which)) {
        free(a);
        return NULL;
    }
    if (key) {
        snprintf(a->key, sizeof a->key, "%s", key);
        a->have_key = 1;
    }
    ss_config *cfg = config_copy_of(c);
    if (!cfg) {
        free(a);
        return NULL;
    }
    ss_error err;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = critical_compute(cfg, a, &err);
    Py_END_ALLOW_THREADS
    ss_config_free(&cfg);
    PyObject *out = st ? raise_error(&err) : critical_result(a);
    free(a->found);
    free(a);
    return out;
}

/* ---- map (cli/cmd_map.c: the CSV's columns) ---- */

typedef struct axis {
    char key[128];
    double lo, hi;
    long n;
} axis;

static double axis_value(const axis *a, long i)
{
    if (a->n == 1)
        return a->lo;
    if (i == a->n - 1)
        return a->hi;
    return a->lo + (a->hi - a->lo) * ((double)i / (double)(a->n - 1));
}

static int axis_check(const char *name, const axis *a, ss_error *err)
{
    const ss_setting *s = ss_setting_find(a->key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0)
        fail(err, SS_ERR_INPUT, "%s: '%.60s' is not a numeric key of the model (see stickslip keys)", name, a->key);
    else if (!(a->n >= 1 && a->n <= 1000000))
        fail(err, SS_ERR_INPUT, "%s: N must be a whole number from 1 to 1e6", name);
    else if (!(a->lo <= a->hi) || (a->n > 1 && a->lo == a->hi))
        fail(err, SS_ERR_INPUT, "%s: LO must be below HI (equal only with N = 1)", name);
    else
        return 0;
    return err->status;
}

/* The map's columns, as the CSV writes them (NaN where a field is empty). */
enum { MAP_STICK_SLIP, MAP_PERIOD, MAP_STICK_FRACTION, MAP_PEAK, MAP_TORQUE_RANGE, MAP_SSI, MAP_K, MAP_DOUBLES };

typedef struct map_args {
    axis x, y;
    long which;
    int threads;          /* >= 1 */
    int model;
    double *out;          /* MAP_DOUBLES planes of nx * ny */
    signed char *verdict; /* nx * ny: enum ss_verdict, -1 window, -2 invalid */
    long invalid;
} map_args;

static void map_store(const map_args *a, size_t at, size_t cells, const ss_map_cell *c)
{
    double *o[MAP_DOUBLES];
    for (int k = 0; k < MAP_DOUBLES; k++) {
        o[k] = a->out + (size_t)k * cells + at;
        *o[k] = NAN;
    }
    a->verdict[at] = c->valid ? (signed char)c->verdict : -2;
    if (!c->valid)
        return;
    double values[5] = {c->period, c->stick_fraction, c->peak, c->torque_range, c->ssi};
    if (a->model != SS_STRING_PENDULUM) {
        if (c->verdict != SS_VERDICT_UNDECIDED)
            *o[MAP_STICK_SLIP] = c->stick_slip;
        for (int k = 0; k < 5; k++)
            if (isfinite(values[k]))
                *o[MAP_PERIOD + k] = values[k];
        if (c->verdict == SS_VERDICT_STICK_SLIP)
            *o[MAP_K] = c->k;
        return;
    }
    a->verdict[at] = -1;
    *o[MAP_STICK_SLIP] = c->stick_slip;
    if (c->steady) { /* as the CSV: 0,,0,peak,0,0 */
        *o[MAP_STICK_FRACTION] = 0.0;
        *o[MAP_PEAK] = c->peak;
        *o[MAP_TORQUE_RANGE] = 0.0;
        *o[MAP_SSI] = 0.0;
        return;
    }
    for (int k = 0; k < 5; k++)
        if ((k > 0 || c->stick_slip) && isfinite(values[k]))
            *o[MAP_PERIOD + k] = values[k];
}

/* The map's cells shared out among threads in blocks taken in turn (a
 * string model's cell, a run from rest, is a block of its own); each thread
 * has its own working config and resolved parameters, as each of the CLI's
 * OpenMP threads has (cli/cmd_map.c), so a cell's value does not depend on
 * which thread computed it or in what order. */
#define MAP_BLOCK 256

typedef struct map_job {
    map_args *a;
    const ss_config *base;
    const ss_params *p;
    int cx, cy;
    size_t cells, block, next, done;
    pthread_mutex_t lock;
    long invalid;
} map_job;

static void *map_thread(void *user)
{
    map_job *job = user;
    map_args *a = job->a;
    ss_params fast = *job->p;
    ss_config *work = ss_config_copy(job->base);
    long invalid = 0;
    size_t done = 0;
    for (; work;) {
        pthread_mutex_lock(&job->lock);
        size_t c0 = job->next;
        job->next = c0 + job->block < job->cells ? c0 + job->block : job->cells;
        size_t c1 = job->next;
        pthread_mutex_unlock(&job->lock);
        if (c0 >= c1)
            break;
        for (size_t k = c0; k < c1; k++) {
            long i = (long)(k % (size_t)a->x.n), j = (long)(k / (size_t)a->x.n);
            ss_map_cell c;
            ss_map_cell_compute(work, &fast, job->cx, job->cy, a->x.key, axis_value(&a->x, i), a->y.key,
                                axis_value(&a->y, j), (size_t)a->which, &c);
            map_store(a, k, job->cells, &c);
            invalid += !c.valid;
        }
        done += c1 - c0;
    }
    pthread_mutex_lock(&job->lock);
    job->invalid += invalid;
    job->done += done;
    pthread_mutex_unlock(&job->lock);
    ss_config_free(&work);
    return NULL;
}

static int map_compute(const ss_config *base, map_args *a, ss_error *err)
{
    if (axis_check("x", &a->x, err) || axis_check("y", &a->y, err))
        return err->status;
    if (strcmp(a->x.key, a->y.key) == 0) {
        fail(err, SS_ERR_INPUT, "map: x and y sweep the same key %s", a->x.key);
        return err->status;
    }
    if ((double)a->x.n * (double)a->y.n > 1e9) {
        fail(err, SS_ERR_INPUT, "map: %ld x %ld cells: at most 1e9", a->x.n, a->y.n);
        return err->status;
    }
    if (!(a->threads >= 1 && a->threads <= 1024)) {
        fail(err, SS_ERR_INPUT, "map: threads %d: must be from 1 to 1024", a->threads);
        return err->status;
    }
    ss_params p;
    if (ss_config_resolve(base, &p, err))
        return err->status;
    a->model = p.string_model;
    if (!(a->which >= 0 && (size_t)a->which < p.n_cases)) {
        fail(err, SS_ERR_INPUT, "case %ld: must be a whole number from 0 to %zu", a->which, p.n_cases - 1);
        return err->status;
    }
    /* the CLI's fast path: both keys patch the resolved parameters */
    int cx = 0, cy = 0;
    if (p.string_model == SS_STRING_PENDULUM && (cx = ss_params_patch_find(&p, a->x.key)) != 0)
        cy = ss_params_patch_find(&p, a->y.key);
    if (!cy)
        cx = 0;
    size_t cells = (size_t)a->x.n * (size_t)a->y.n;
    a->out = malloc(cells * MAP_DOUBLES * sizeof *a->out);
    a->verdict = malloc(cells);
    if (!a->out || !a->verdict) {
        fail(err, SS_ERR_NOMEM, "map: out of memory");
        return err->status;
    }
    map_job job = {a, base, &p, cx, cy, cells, p.string_model == SS_STRING_PENDULUM ? MAP_BLOCK : 1, 0, 0,
                   PTHREAD_MUTEX_INITIALIZER, 0};
    size_t threads = (size_t)a->threads < cells ? (size_t)a->threads : cells;
    pthread_t tid[1024];
    size_t started = 0;
    for (; started + 1 < threads; started++)
        if (pthread_create(&tid[started], NULL, map_thread, &job))
            break; /* fewer threads: the others share the work */
    map_thread(&job);
    for (size_t t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    pthread_mutex_destroy(&job.lock);
    a->invalid = job.invalid;
    if (job.done < cells) { /* no thread could copy the config */
        fail(err, SS_ERR_NOMEM, "map: out of memory");
        return err->status;
    }
    return 0;
}

static PyObject *core_map(PyObject *unused, PyObject *args)
{
    (void)unused;
    PyObject *c;
    const char *xk, *yk;
    map_args a;
    memset(&a, 0, sizeof a);
    if (!PyArg_ParseTuple(args, "Osddlsddlli:map", &c, &xk, &a.x.lo, &a.x.hi, &a.x.n, &yk, &a.y.lo, &a.y.hi, &a.y.n,
                          &a.which, &a.threads))
        return NULL;
    ss_error err;
    if (strlen(xk) >= sizeof a.x.key || strlen(yk) >= sizeof a.y.key)
        return raise_status(SS_ERR_INPUT, "", "map: key too long");
    snprintf(a.x.key, sizeof a.x.key, "%s", xk);
    snprintf(a.y.key, sizeof a.y.key, "%s", yk);
    ss_config *cfg = config_copy_of(c);
    if (!cfg)
        return NULL;
    int st;
    Py_BEGIN_ALLOW_THREADS
    st = map_compute(cfg, &a, &err);
    Py_END_ALLOW_THREADS
    ss_config_free(&cfg);
    PyObject *out = NULL;
    if (st) {
        raise_error(&err);
    } else {
        size_t cells = (size_t)a.x.n * (size_t)a.y.n;
        PyObject *x = PyList_New(a.x.n), *y = PyList_New(a.y.n);
        for (long i = 0; x && i < a.x.n; i++)
            PyList_SET_ITEM(x, i, PyFloat_FromDouble(axis_value(&a.x, i)));
        for (long j = 0; y && j < a.y.n; j++)
            PyList_SET_ITEM(y, j, PyFloat_FromDouble(axis_value(&a.y, j)));
        PyObject *d = PyByteArray_FromStringAndSize((const char *)a.out, (Py_ssize_t)(cells * MAP_DOUBLES * sizeof(double)));
        PyObject *v = PyByteArray_FromStringAndSize((const char *)a.verdict, (Py_ssize_t)cells);
        if (x && y && d && v)
            out = Py_BuildValue("(iNNNNl)", a.model, x, y, d, v, a.invalid);
        else {
            Py_XDECREF(x);
            Py_XDECREF(y);
            Py_XDECREF(d);
            Py_XDECREF(v);
        }
    }
    free(a.out);
    free(a.verdict);
    return out;
}

/* ---- names ---- */

static PyObject *core_names(PyObject *unused, PyObject *noargs)
{
    (void)unused;
    (void)noargs;
    PyObject *verdicts = PyTuple_New(5);
    for (int v = 0; verdicts && v < 5; v++)
        PyTuple_SET_ITEM(verdicts, v, PyUnicode_FromString(ss_verdict_name(v)));
    PyObject *phases = Py_BuildValue("{i:s,i:s,i:s}", SS_PHASE_STICK, ss_phase_name(SS_PHASE_STICK),
                                     SS_PHASE_SLIP_FORWARD, ss_phase_name(SS_PHASE_SLIP_FORWARD),
                                     SS_PHASE_SLIP_BACKWARD, ss_phase_name(SS_PHASE_SLIP_BACKWARD));
    if (!verdicts || !phases) {
        Py_XDECREF(verdicts);
        Py_XDECREF(phases);
        return NULL;
    }
    return Py_BuildValue("(NN)", verdicts, phases);
}

/* ---- the module ---- */

static PyMethodDef config_methods[] = {
    {"load_paper", (PyCFunction)config_load_paper, METH_NOARGS, "Set the paper's case (Sect. 3.1)."},
    {"load_file", (PyCFunction)config_load_file, METH_VARARGS, "Read an INI config file on top of this config."},
    {"load_string", (PyCFunction)config_load_string, METH_VARARGS, "Read INI text on top of this config."},
    {"set_text", (PyCFunction)config_set_text, METH_VARARGS, "Set a key from text (as the config file or -s)."},
    {"set_number", (PyCFunction)config_set_number, METH_VARARGS, "Set a numeric key from a float."},
    {"number", (PyCFunction)config_number, METH_VARARGS, "A numeric key's value (a list's first), or None."},
    {"name_value", (PyCFunction)config_name_value, METH_VARARGS, "A name or text key's value, or None."},
    {"is_set", (PyCFunction)config_is_set, METH_VARARGS, "Whether the key holds a value."},
    {"kind", (PyCFunction)config_kind, METH_VARARGS | METH_STATIC, "A key's kind: 0 number, 1 list, 2 name, 3 text; None: no such key."},
    {"to_ini", (PyCFunction)config_to_ini, METH_NOARGS, "The config as INI text that reads back to the same values."},
    {"copy", (PyCFunction)config_copy, METH_NOARGS, "An independent copy."},
    {"__copy__", (PyCFunction)config_copy, METH_NOARGS, NULL},
    {"__deepcopy__", (PyCFunction)config_deepcopy, METH_O, NULL},
    {NULL, NULL, 0, NULL}};

static PyTypeObject config_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "stickslip._core.Config",
    .tp_basicsize = sizeof(config_object),
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "A stickslip configuration (an ss_config): empty when created.",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)config_init,
    .tp_dealloc = (destructor)config_dealloc,
    .tp_methods = config_methods,
};

static PyMethodDef core_methods[] = {
    {"params", core_params, METH_O, "params(config): the resolved equivalents, as params --json."},
    {"cycle", core_cycle, METH_VARARGS, "cycle(config[, duration, settle]): as cycle --json."},
    {"simulate", core_simulate, METH_VARARGS, "simulate(config, duration, dt, case, cycles, start): (model, records)."},
    {"critical", core_critical, METH_VARARGS, "critical(config, key, lo, hi, points, case): as critical --json."},
    {"map", core_map, METH_VARARGS, "map(config, xkey, xlo, xhi, xn, ykey, ylo, yhi, yn, case, threads): the map's planes."},
    {"names", core_names, METH_NOARGS, "(verdict names, phase names)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef core_module = {PyModuleDef_HEAD_INIT, "stickslip._core",
                                         "The C library under the stickslip package.", -1, core_methods,
                                         NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__core(void)
{
    if (PyType_Ready(&config_type) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&core_module);
    if (!m)
        return NULL;
    error_base = PyErr_NewExceptionWithDoc("stickslip.Error", "An error of the stickslip library.", NULL, NULL);
    PyObject *input_bases = error_base ? PyTuple_Pack(2, error_base, PyExc_ValueError) : NULL;
    PyObject *solver_bases = error_base ? PyTuple_Pack(2, error_base, PyExc_RuntimeError) : NULL;
    input_error = input_bases ? PyErr_NewExceptionWithDoc("stickslip.InputError",
                                                          "Invalid input (SS_ERR_INPUT) or a file that cannot be read (SS_ERR_IO).",
                                                          input_bases, NULL)
                              : NULL;
    solver_error = solver_bases ? PyErr_NewExceptionWithDoc("stickslip.SolverError",
                                                            "A numerical failure or the event limit (SS_ERR_NUMERIC, SS_ERR_EVENT_LIMIT).",
                                                            solver_bases, NULL)
                                : NULL;
    Py_XDECREF(input_bases);
    Py_XDECREF(solver_bases);
    Py_INCREF(&config_type);
    if (!input_error || !solver_error || PyModule_AddObject(m, "Config", (PyObject *)&config_type) ||
        PyModule_AddObjectRef(m, "Error", error_base) || PyModule_AddObjectRef(m, "InputError", input_error) ||
        PyModule_AddObjectRef(m, "SolverError", solver_error) ||
        PyModule_AddStringConstant(m, "version", STICKSLIP_VERSION)) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
