/* `stickslip params`: the equivalent parameters (Eqs. 1-7, 15-16). */
#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: stickslip params [OPTIONS]\n"
    "\n"
    "Equivalent parameters of the string (Eqs. 1-7, 15-16): inertia J, stiffness K_D, damping c,\n"
    "natural frequency, damping ratio, effective friction radius, table speed and friction torques.\n"
    "JSON keys: inertia_kg_m2, stiffness_Nm_per_rad, damping_Nms_per_rad, natural_frequency_rad_s,\n"
    "damping_ratio, effective_radius_m, table_speed_rad_s, kinetic_torque_Nm, static_torque_Nm (list),\n"
    "damping_model, sections, section_list: [{name, length_m, od_m, id_m, density_kg_m3,\n"
    "shear_modulus_Pa}] (top first); with string.model = lumped also lumped: {nodes, drive_mode,\n"
    "drive_inertia_kg_m2, drive_kp_Nms_per_rad, drive_ki_Nm_per_rad, drive_torque_Nm, bit_inertia_kg_m2,\n"
    "friction_law, natural_frequencies_rad_s; under friction.law = lugre also lugre_stiffness_Nm_per_rad,\n"
    "lugre_damping_Nms_per_rad, lugre_viscous_Nms_per_rad (SI whatever the units), stribeck_exponent,\n"
    "stick_speed_rad_s}; with string.model = distributed also distributed:\n"
    "{nodes, step_s, cell_min_m, cell_max_m, length_m, breakoff_torque_Nm, rotating_torque_Nm,\n"
    "torque_swing_Nm, ...}.\n"
    "With --units field on the command line the keys in rad_s, Nm and m change suffix to rpm, kft_lbf\n"
    "and ft (table_speed_rpm, kinetic_torque_kft_lbf, length_ft) and their values are converted; the\n"
    "text shows each section's name, speeds in rad/s with rpm beside (field units: rpm, kft.lbf, ft).\n"
    "\n"
    "options:\n%s";

/* A speed's text in the units in use: "1.6405 rad/s (15.666 rpm)" in SI
 * (with the rpm as note), "15.666 rpm" in field units. */
static void speed_line(const char *label, double v, const char *paper_text, int paper, const char *note)
{
    const cli_units *u = cli_units_in_use();
    printf("  %-22s %-10.5g %-11s", label, cli_units_value(u, CLI_Q_SPEED, v), cli_units_label(u, CLI_Q_SPEED));
    int after = (note && *note) || (!note && !u->field);
    if (paper && *paper_text)
        printf(after ? " %-10s" : " %s", paper_text);
    if (note && *note)
        printf(" %s", note);
    else if (!note && !u->field)
        printf(" (%.5g rpm)", v * 60.0 / (2.0 * 3.14159265358979323846));
    printf("\n");
}

void cli_params_print(const ss_params *p, int paper)
{
    const cli_units *u = cli_units_in_use();
    printf("Equivalent parameters (Eqs. 1-7, 15-16)%s\n", paper ? "                    paper" : "");
    if (p->n_sections)
        printf("  string                 %zu section%s\n", p->n_sections, p->n_sections == 1 ? "" : "s");
    else if (p->chain_given)
        printf("  string                 %zu nodes ([chain]; J, K its Rayleigh equivalents)\n", p->nodes);
    else
        printf("  string                 lumped ([lumped])\n");
    printf("  inertia J              %-10.5g kg m^2      %s\n", p->inertia, paper ? "124.7" : "");
    printf("  stiffness K_D          %-10.5g N m/rad     %s\n", p->stiffness, paper ? "335.6" : "");
    /* the paper's values are SI: in field units they say so */
    speed_line("natural frequency", p->natural_frequency, u->field ? "1.64 rad/s" : "1.64", paper, NULL);
    printf("  damping ratio xi       %-10.5g\n", p->damping_ratio);
    printf("  damping c              %-10.5g N m s/rad\n", p->damping);
    if (isfinite(p->effective_radius))
        printf("  friction radius Rbar   %-10.5g %-11s (2/3 R_B, Eq. 7)\n", cli_units_value(u, CLI_Q_LENGTH, p->effective_radius),
               cli_units_label(u, CLI_Q_LENGTH));
    if (isnan(p->rpm)) {
        printf("  table speed phi        -          (constant motor torque)\n");
    } else {
        char rpm[40];
        snprintf(rpm, sizeof rpm, "(%.6g rpm)", p->rpm);
        speed_line("table speed phi", p->table_speed, "", paper, u->field ? "" : rpm);
    }
    printf("  kinetic torque T_K     %-10.5g %s\n", cli_units_value(u, CLI_Q_TORQUE, p->kinetic_torque),
           cli_units_label(u, CLI_Q_TORQUE));
    if (p->chain_given && p->damping == 0.0)
        printf("  damping model          [chain] dampers\n");
    else
        printf("  damping model          %s\n", p->model->name);
}

cJSON *cli_params_json(const ss_params *p)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "inertia_kg_m2", p->inertia);
    cli_json_number(o, "stiffness_Nm_per_rad", p->stiffness);
    cli_json_number(o, "damping_Nms_per_rad", p->damping);
    cli_json_quantity(o, "natural_frequency", CLI_Q_SPEED, p->natural_frequency);
    cli_json_number(o, "damping_ratio", p->damping_ratio);
    cli_json_quantity(o, "effective_radius", CLI_Q_LENGTH, p->effective_radius);
    cli_json_quantity(o, "table_speed", CLI_Q_SPEED, p->table_speed);
    cli_json_quantity(o, "kinetic_torque", CLI_Q_TORQUE, p->kinetic_torque);
    cJSON *ts = cli_json_quantity_array(o, "static_torque", CLI_Q_TORQUE);
    for (size_t i = 0; i < p->n_cases; i++)
        cJSON_AddItemToArray(ts, cli_json_quantity_item(CLI_Q_TORQUE, p->static_torque[i]));
    cJSON_AddStringToObject(o, "damping_model", p->model->name);
    cJSON_AddNumberToObject(o, "sections", (double)p->n_sections);
    return o;
}

/* The config's sections and their names, for params (before the config is freed). */
typedef struct section_list {
    size_t n;
    ss_section sec[SS_MAX_SECTIONS];
    char name[SS_MAX_SECTIONS][SS_MAX_TEXT];
} section_list;

static void sections_of(const ss_config *cfg, const ss_params *p, section_list *l)
{
    ss_error err;
    l->n = 0;
    for (size_t i = 0; i < p->n_sections && i < SS_MAX_SECTIONS; i++)
        if (ss_config_section_at(cfg, i, &l->sec[i], l->name[i], sizeof l->name[i], &err) == SS_OK)
            l->n = i + 1;
}

static void sections_print(const section_list *l)
{
    for (size_t i = 0; i < l->n; i++) {
        const ss_section *s = &l->sec[i];
        double f = cli_units_in_use()->length;
        const char *m = cli_units_label(cli_units_in_use(), CLI_Q_LENGTH);
        printf("  %-22s L %.6g %s, od %.5g %s, id %.5g %s, rho %.5g kg/m^3, G %.4g Pa\n", l->name[i], s->length * f, m,
               s->od * f, m, s->id * f, m, s->density, s->shear_modulus);
    }
}

static void sections_json(const section_list *l, cJSON *root)
{
    cJSON *a = cJSON_AddArrayToObject(root, "section_list");
    for (size_t i = 0; i < l->n; i++) {
        const ss_section *s = &l->sec[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", l->name[i]);
        cli_json_quantity(o, "length", CLI_Q_LENGTH, s->length);
        cli_json_quantity(o, "od", CLI_Q_LENGTH, s->od);
        cli_json_quantity(o, "id", CLI_Q_LENGTH, s->id);
        cli_json_number(o, "density_kg_m3", s->density);
        cli_json_number(o, "shear_modulus_Pa", s->shear_modulus);
        cJSON_AddItemToArray(a, o);
    }
}

int cli_cmd_params(int argc, char **argv)
{
    cli_common c;
    int st = cli_parse_simple("params", argc, argv, help, &c);
    if (st >= 0)
        return st;
    ss_params p;
    ss_config *cfg = NULL;
    st = cli_load_config(&c, &cfg);
    if (!st)
        st = cli_resolve(&c, cfg, &p);
    if (st) {
        ss_config_free(&cfg);
        return st;
    }
    /* The lumped string's chain is built before anything is printed, so
     * an error leaves stdout empty. */
    ss_chain *ch = NULL;
    ss_dstring_facts facts;
    int distributed = p.string_model == SS_STRING_DISTRIBUTED;
    if (p.string_model == SS_STRING_LUMPED)
        st = cli_lumped_chain(&c, cfg, 0, &ch);
    else if (distributed)
        st = cli_distributed_facts(&c, cfg, 0, &facts);
    static section_list sections;
    sections_of(cfg, &p, &sections);
    ss_config_free(&cfg);
    if (st)
        return st;
    if (c.json) {
        cJSON *root = cli_params_json(&p);
        sections_json(&sections, root);
        if (ch)
            cli_lumped_params(ch, root);
        if (distributed)
            cli_distributed_params(&facts, root);
        ss_chain_free(&ch);
        return cli_json_print(root);
    }
    cli_params_print(&p, cli_is_paper_default(&c));
    sections_print(&sections);
    if (ch)
        cli_lumped_params(ch, NULL);
    if (distributed)
        cli_distributed_params(&facts, NULL);
    ss_chain_free(&ch);
    return cli_finish_stdout();
}
