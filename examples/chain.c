/*
 * The lumped-string API in a few lines: the four-inertia string of
 * Navarro-Lopez & Cortes (J. Sound Vib. 2007) built by hand, driven by a
 * constant motor torque with exponential bit friction, run for 1000 s and
 * measured after 500 s. Build against an installed stickslip:
 *   cc -std=c11 chain.c $(pkg-config --cflags stickslip) \
 *      $(pkg-config --static --libs stickslip) -o chain
 */
#include <stdio.h>

#include <stickslip.h>

int main(void)
{
    static const double inertia[] = {930.0, 2782.25, 750.0, 471.9698};
    static const double stiffness[] = {698.063, 1080.0, 907.48};
    static const double damping[] = {139.6126, 190.0, 181.49};
    static const double ground[] = {425.0, 0.0, 0.0, 50.0};
    ss_chain *c = ss_chain_create(4);
    if (!c)
        return 1;
    for (size_t i = 0; i < 4; i++) {
        c->inertia[i] = inertia[i];
        c->ground_damping[i] = ground[i];
        if (i < 3) {
            c->stiffness[i] = stiffness[i];
            c->damping[i] = damping[i];
        }
    }
    c->drive.mode = SS_DRIVE_TORQUE;
    c->drive.torque = 10000.0;
    const double arm = 97347.0 * 0.155575; /* W_ob R_b */
    c->friction.law = ss_friction_law_find("exponential");
    c->friction.static_torque = 0.8 * arm;
    c->friction.kinetic_torque = 0.5 * arm;
    c->friction.stribeck_speed = 1.0 / 0.9;
    ss_chain_options o = {SS_METHOD_AUTO, 1000.0, 1e-3, 0.0, 0.0, 0};
    ss_chain_cycle cy;
    ss_error err;
    int st = ss_chain_analyse(c, &o, 500.0, &cy, &err);
    ss_chain_free(&c);
    if (st) {
        fprintf(stderr, "chain: %s\n", err.message);
        return 1;
    }
    printf("stick-slip %s, period %.2f s, bit speed %.2f to %.2f rad/s\n", cy.stick_slip ? "yes" : "no",
           cy.period, cy.bit_speed_min, cy.bit_speed_max);
    return 0;
}
