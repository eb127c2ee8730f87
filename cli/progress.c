/* The progress bar that long commands (map, critical on the lumped string)
 * draw on stderr when it is a terminal (see cli.h). */
#include <stdio.h>

#include "cli.h"

void cli_progress(const char *label, long done, long total)
{
    int width = 40, filled = (int)(width * done / total);
    fprintf(stderr, "\r%s [%.*s%*s] %3ld%%", label, filled, "########################################",
            width - filled, "", 100 * done / total);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}
