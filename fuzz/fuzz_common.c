/* fuzz_common.h */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "fuzz_common.h"

static int input_fd = -1;
static char input_path[4096];
static char temp_path[4096]; /* non-empty: a temp file to unlink at exit */

void fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    dprintf(2, "fuzz: invariant broken: ");
    vdprintf(2, fmt, ap);
    dprintf(2, "\n");
    va_end(ap);
    abort();
}

static void remove_temp(void)
{
    if (temp_path[0])
        unlink(temp_path);
}

void fuzz_init(const char *name)
{
    input_fd = memfd_create(name, MFD_CLOEXEC);
    if (input_fd >= 0) {
        snprintf(input_path, sizeof input_path, "/proc/self/fd/%d", input_fd);
        if (access(input_path, R_OK) != 0) { /* no /proc */
            close(input_fd);
            input_fd = -1;
        }
    }
    if (input_fd < 0) {
        const char *dir = getenv("TMPDIR");
        snprintf(temp_path, sizeof temp_path, "%s/stickslip-fuzz-%s-XXXXXX", dir && *dir ? dir : "/tmp", name);
        input_fd = mkstemp(temp_path);
        if (input_fd < 0) {
            dprintf(2, "fuzz: cannot create a temporary file %s: %s\n", temp_path, strerror(errno));
            exit(1);
        }
        snprintf(input_path, sizeof input_path, "%s", temp_path);
        atexit(remove_temp);
    }
    const char *verbose = getenv("FUZZ_VERBOSE");
    if (!verbose || !*verbose || strcmp(verbose, "0") == 0) {
        FILE *null = fopen("/dev/null", "w");
        if (null)
            stderr = null; /* glibc: stderr is an ordinary variable */
    }
}

const char *fuzz_file_write(const uint8_t *data, size_t size)
{
    if (ftruncate(input_fd, 0) != 0)
        fuzz_fail("ftruncate: %s", strerror(errno));
    size_t done = 0;
    while (done < size) {
        ssize_t n = pwrite(input_fd, data + done, size - done, (off_t)done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            fuzz_fail("pwrite: %s", strerror(errno));
        done += (size_t)n;
    }
    return input_path;
}

static int finite_at_least(double v, double lo)
{
    return isfinite(v) && v >= lo;
}

void fuzz_check_params(const ss_params *p)
{
    if (p->n_cases < 1 || p->n_cases > SS_MAX_CASES)
        fuzz_fail("n_cases = %zu", p->n_cases);
    if (p->n_sections > SS_MAX_SECTIONS)
        fuzz_fail("n_sections = %zu", p->n_sections);
    if (!(finite_at_least(p->inertia, 0.0) && p->inertia > 0.0))
        fuzz_fail("inertia = %g", p->inertia);
    if (!(finite_at_least(p->stiffness, 0.0) && p->stiffness > 0.0))
        fuzz_fail("stiffness = %g", p->stiffness);
    if (!finite_at_least(p->damping, 0.0))
        fuzz_fail("damping = %g", p->damping);
    /* xi = c / (2 sqrt(K J)) (Eq. 16), here without overflow or underflow
     * in K J: the resolved ratio must agree with its damping to rounding. */
    double xi = p->damping / (2.0 * sqrt(p->stiffness) * sqrt(p->inertia));
    if (!finite_at_least(p->damping_ratio, 0.0) || !(fabs(p->damping_ratio - xi) <= 1e-12 * xi))
        fuzz_fail("damping_ratio = %g, but damping %g / (2 sqrt(stiffness %g * inertia %g)) = %.17g",
                  p->damping_ratio, p->damping, p->stiffness, p->inertia, xi);
    if (!(finite_at_least(p->natural_frequency, 0.0) && p->natural_frequency > 0.0))
        fuzz_fail("natural_frequency = %g", p->natural_frequency);
    int no_speed = p->string_model == SS_STRING_LUMPED && isnan(p->rpm) && isnan(p->table_speed); /* torque drive */
    if (!no_speed && (!(finite_at_least(p->rpm, 0.0) && p->rpm > 0.0) ||
                      !(finite_at_least(p->table_speed, 0.0) && p->table_speed > 0.0)))
        fuzz_fail("rpm = %g, table_speed = %g", p->rpm, p->table_speed);
    if (!finite_at_least(p->kinetic_torque, 0.0))
        fuzz_fail("kinetic_torque = %g", p->kinetic_torque);
    if (!p->model)
        fuzz_fail("no damping model");
    if (!p->friction_from_torques && !finite_at_least(p->mu_k, 0.0))
        fuzz_fail("mu_k = %g", p->mu_k);
    for (size_t i = 0; i < p->n_cases; i++) {
        if (!isfinite(p->static_torque[i]) || p->static_torque[i] < p->kinetic_torque)
            fuzz_fail("case %zu: static_torque = %g, kinetic_torque = %g", i + 1, p->static_torque[i],
                      p->kinetic_torque);
        if (!p->friction_from_torques && (!isfinite(p->mu_s[i]) || p->mu_s[i] < p->mu_k))
            fuzz_fail("case %zu: mu_s = %g, mu_k = %g", i + 1, p->mu_s[i], p->mu_k);
        /* The pendulum of each case must be valid; a lumped string is checked
         * as a chain instead (fuzz_config.c), and with a torque drive has no
         * table speed. */
        ss_system sys = ss_params_system(p, i);
        ss_error err;
        if (!no_speed && ss_system_check(&sys, &err))
            fuzz_fail("case %zu: resolved system fails ss_system_check: %s", i + 1, err.message);
    }
}
