/* JSON output through cJSON (Debian's libcjson). Numbers are written as
 * the shortest of %.15g, %.16g and %.17g that reads back as exactly the
 * same double (cJSON's own printer accepts %.15g when it reads back within
 * an ulp or so, which is not a round trip), and NaN/Inf become null. The
 * program never calls setlocale, so printf's decimal point is '.'. A
 * quantity with a field counterpart (speed, torque, length) is written in
 * the JSON unit system (cli/units_out.c) under a key with its suffix. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

cJSON *cli_json_number_item(double v)
{
    if (!isfinite(v))
        return cJSON_CreateNull();
    char text[32];
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(text, sizeof text, "%.*g", digits, v);
        if (strtod(text, NULL) == v)
            break;
    }
    return cJSON_CreateRaw(text);
}

void cli_json_number(cJSON *obj, const char *key, double v)
{
    cJSON_AddItemToObject(obj, key, cli_json_number_item(v));
}

int cli_json_print(cJSON *root)
{
    char *text = root ? cJSON_Print(root) : NULL;
    cJSON_Delete(root);
    if (!text)
        return cli_fail(CLI_EXIT_IO, "out of memory printing JSON");
    int bad = fputs(text, stdout) < 0 || fputc('\n', stdout) == EOF || fflush(stdout) != 0;
    free(text);
    if (bad)
        return cli_fail(CLI_EXIT_IO, "cannot write to standard output");
    return CLI_EXIT_OK;
}

/* base + "_" + the JSON system's suffix of q. */
static const char *json_key(char *buf, size_t size, const char *base, cli_quantity q)
{
    snprintf(buf, size, "%s_%s", base, cli_units_suffix(cli_units_json(), q));
    return buf;
}

void cli_json_quantity(cJSON *obj, const char *base, cli_quantity q, double v)
{
    char key[96];
    cli_json_number(obj, json_key(key, sizeof key, base, q), cli_units_value(cli_units_json(), q, v));
}

cJSON *cli_json_quantity_item(cli_quantity q, double v)
{
    return cli_json_number_item(cli_units_value(cli_units_json(), q, v));
}

cJSON *cli_json_quantity_array(cJSON *obj, const char *base, cli_quantity q)
{
    char key[96];
    return cJSON_AddArrayToObject(obj, json_key(key, sizeof key, base, q));
}
