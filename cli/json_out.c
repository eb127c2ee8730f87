/* JSON output through cJSON (Debian's libcjson): numbers print so they
 * read back exactly (%.15g, else %.17g), and NaN/Inf become null. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>

#include "cli.h"

void cli_json_number(cJSON *obj, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(obj, key, v);
    else
        cJSON_AddNullToObject(obj, key);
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
