/* JSON output through cJSON (Debian's libcjson). Numbers are written as
 * the shortest of %.15g, %.16g and %.17g that reads back as exactly the
 * same double (cJSON's own printer accepts %.15g when it reads back within
 * an ulp or so, which is not a round trip), and NaN/Inf become null. The
 * program never calls setlocale, so printf's decimal point is '.'. */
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
