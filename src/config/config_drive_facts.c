/*
 * The facts of a config's top drive for the impedance analysis
 * (include/stickslip/config/drive_facts.h): the lumped string's chain
 * (ss_config_chain) or the distributed string (ss_config_dstring) is built
 * as a run would build it, so the drive and its tuned gains are those in
 * force; zeta is the string's impedance at the top as the tunings take it
 * (ss_config_top_impedance for the lumped string, the distributed
 * string's own). The pendulum's rotary
 * table is an imposed speed: a speed drive, with zeta = sqrt(K J) of its
 * equivalents and omega_n as its one mode.
 */
#include "stickslip/config/drive_facts.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/chain/chain.h"
#include "stickslip/distributed/dstring.h"

static void clear_modes(ss_drive_facts *f)
{
    for (size_t k = 0; k < SS_DRIVE_FACTS_MODES; k++)
        f->modes[k] = NAN;
    f->n_modes = 0;
}

static int lumped_facts(const ss_config *cfg, const ss_params *p, size_t i, ss_drive_facts *f, ss_error *err)
{
    ss_chain *ch = NULL;
    int st = ss_config_chain(cfg, i, &ch, err);
    if (st)
        return st;
    f->drive = ch->drive;
    f->drive_inertia = ch->inertia[0];
    st = ss_config_top_impedance(cfg, p, ch, &f->impedance, err);
    if (!st)
        st = ss_chain_natural_frequencies(ch, SS_END_FIXED, SS_END_FREE, f->modes, SS_DRIVE_FACTS_MODES, &f->n_modes,
                                          err);
    ss_chain_free(&ch);
    return st;
}

static int distributed_facts(const ss_config *cfg, const ss_params *p, size_t i, ss_drive_facts *f, ss_error *err)
{
    ss_dstring *s = NULL;
    int st = ss_config_dstring(cfg, i, 0.0, &s, err);
    if (st)
        return st;
    f->drive = s->drive;
    f->drive_inertia = s->drive_inertia;
    f->impedance = s->impedance[0];
    double bit_inertia = s->bit_inertia;
    ss_dstring_free(&s);
    ss_section *sec = NULL;
    st = ss_config_sections(cfg, &sec, err);
    if (!st)
        st = ss_sections_natural_frequencies(sec, p->n_sections, bit_inertia, f->modes, SS_DRIVE_FACTS_MODES,
                                             &f->n_modes, err);
    free(sec);
    return st;
}

int ss_config_drive_facts(const ss_config *cfg, size_t case_index, ss_drive_facts *f, ss_error *err)
{
    memset(f, 0, sizeof *f);
    clear_modes(f);
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (case_index >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s", "friction case %zu: there are %zu", case_index + 1,
                            p.n_cases);
    f->string_model = p.string_model;
    if (p.string_model == SS_STRING_LUMPED)
        st = lumped_facts(cfg, &p, case_index, f, err);
    else if (p.string_model == SS_STRING_DISTRIBUTED)
        st = distributed_facts(cfg, &p, case_index, f, err);
    else {
        f->drive.mode = SS_DRIVE_SPEED;
        f->drive.speed = p.table_speed;
        f->drive_inertia = NAN;
        f->impedance = sqrt(p.stiffness * p.inertia);
        f->modes[0] = p.natural_frequency;
        f->n_modes = 1;
    }
    if (st) {
        clear_modes(f);
        return st;
    }
    for (size_t k = f->n_modes; k < SS_DRIVE_FACTS_MODES; k++)
        f->modes[k] = NAN;
    return SS_OK;
}
