/*
 * The sweep's fast path (ss_params_patch) against the general one
 * (ss_config_set_number + ss_config_resolve), bit for bit: random pairs of
 * keys with random values, valid and not, on three base configs (the paper's
 * case with friction coefficients and five cases, the same with
 * kelvin-voigt damping, and one with torques given). Whenever both patches
 * succeed the general path must succeed too and give identical parameters
 * (memcmp of the whole ss_params), also along chains of cells patched in
 * place one after another as stickslip map does; a key the fast path does
 * not handle must say so (code 0), and the fast path must be taken often.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

static uint64_t state = 0x2545f4914f6cdd1dULL;
static double uniform(double lo, double hi)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return lo + (hi - lo) * ((double)(state >> 11) / 9007199254740992.0);
}

typedef struct key_range {
    const char *key;
    double lo, hi; /* random values, some outside what the key or the model allows */
} key_range;

static const key_range keys[] = {
    {"drive.rpm", -20.0, 400.0},         {"bit.wob", -1e4, 3e5},
    {"friction.mu_s", 0.2, 1.3},         {"friction.mu_k", 0.1, 0.9},
    {"friction.static_torque", -100.0, 20000.0}, {"friction.kinetic_torque", -100.0, 15000.0},
    {"damping.ratio", 0.0, 1.5},         {"bit.radius", 0.01, 0.3},
};
#define N_KEYS (sizeof keys / sizeof keys[0])

static ss_config *base_config(int which)
{
    ss_error err;
    ss_config *cfg = ss_config_create();
    int st;
    if (which < 2) {
        st = ss_config_load_paper(cfg, &err);
        if (!st && which == 1)
            st = ss_config_set(cfg, "damping.model", "kelvin-voigt", &err);
    } else {
        st = ss_config_set(cfg, "lumped.inertia", "124.7", &err);
        if (!st)
            st = ss_config_set(cfg, "lumped.stiffness", "335.6", &err);
        if (!st)
            st = ss_config_set(cfg, "damping.ratio", "0.1", &err);
        if (!st)
            st = ss_config_set(cfg, "drive.rpm", "100", &err);
        if (!st)
            st = ss_config_set(cfg, "friction.static_torque", "9000 8500 7000", &err);
        if (!st)
            st = ss_config_set(cfg, "friction.kinetic_torque", "5760", &err);
        if (!st)
            st = ss_config_set(cfg, "bit.radius", "0.108", &err);
    }
    CHECK(st == 0, "base config %d: %s", which, err.message);
    return cfg;
}

int main(void)
{
    long fast = 0, fell_back = 0, unhandled = 0, trials = 0;
    for (int which = 0; which < 3; which++) {
        ss_config *base = base_config(which);
        ss_params p0;
        ss_error err;
        CHECK(ss_config_resolve(base, &p0, &err) == 0, "base %d resolves: %s", which, err.message);
        for (int t = 0; t < 4000; t++) {
            size_t kx = (size_t)uniform(0.0, (double)N_KEYS), ky = (size_t)uniform(0.0, (double)N_KEYS);
            if (kx == ky)
                continue;
            /* a chain of cells, patched in place one after another as the
             * map does (a refused patch leaves the parameters as they were) */
            ss_params pf;
            memcpy(&pf, &p0, sizeof pf);
            int cx = ss_params_patch_find(&pf, keys[kx].key), cy = ss_params_patch_find(&pf, keys[ky].key);
            if (!cx || !cy) {
                unhandled++;
                trials++;
                CHECK(ss_params_patch(&pf, 0, 1.0) == 1 && memcmp(&pf, &p0, sizeof pf) == 0,
                      "code 0 leaves the parameters alone");
                continue;
            }
            for (int cell = 0; cell < 8; cell++, trials++) {
                double vx = uniform(keys[kx].lo, keys[kx].hi), vy = uniform(keys[ky].lo, keys[ky].hi);
                /* the general path */
                ss_config *cfg = ss_config_copy(base);
                ss_params pg;
                int sg = ss_config_set_number(cfg, keys[kx].key, vx, &err) ||
                         ss_config_set_number(cfg, keys[ky].key, vy, &err) || ss_config_resolve(cfg, &pg, &err);
                ss_config_free(&cfg);
                /* the fast path */
                ss_params before;
                memcpy(&before, &pf, sizeof before);
                int rx = ss_params_patch(&pf, cx, vx);
                if (rx)
                    CHECK(memcmp(&pf, &before, sizeof pf) == 0, "a refused patch of %s leaves p untouched",
                          keys[kx].key);
                memcpy(&before, &pf, sizeof before);
                int ry = rx ? 1 : ss_params_patch(&pf, cy, vy);
                if (ry && !rx)
                    CHECK(memcmp(&pf, &before, sizeof pf) == 0, "a refused patch of %s leaves p untouched",
                          keys[ky].key);
                if (rx || ry) {
                    fell_back++;
                    continue;
                }
                fast++;
                CHECK(sg == 0, "base %d, %s = %.17g, %s = %.17g: patched, but the general path fails (%s)", which,
                      keys[kx].key, vx, keys[ky].key, vy, err.message);
                CHECK(sg != 0 || memcmp(&pf, &pg, sizeof pf) == 0,
                      "base %d, cell %d, %s = %.17g, %s = %.17g: patched parameters differ from the resolved ones",
                      which, cell, keys[kx].key, vx, keys[ky].key, vy);
            }
        }
        ss_config_free(&base);
    }
    /* which keys are handled: never the ones that reach the rest of the resolution */
    ss_config *paper = base_config(0);
    ss_params p;
    ss_error err;
    ss_config_resolve(paper, &p, &err);
    CHECK(ss_params_patch_find(&p, "damping.ratio") == 0 && ss_params_patch_find(&p, "bit.radius") == 0 &&
              ss_params_patch_find(&p, "friction.static_torque") == 0 && ss_params_patch_find(&p, "no.such") == 0 &&
              ss_params_patch_find(&p, "drive.rpm") > 0 && ss_params_patch_find(&p, "friction.mu_s") > 0,
          "the keys the fast path handles");
    ss_config_free(&paper);
    printf("%ld trials: %ld patched and compared, %ld refused (general path), %ld keys not handled\n", trials, fast,
           fell_back, unhandled);
    CHECK(fast > trials / 10, "the fast path is taken in %ld of %ld trials", fast, trials);
    return check_report("test_params_patch");
}
