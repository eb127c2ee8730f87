/*
 * A test's input file: text written to a fresh /tmp/PREFIX_XXXXXX (mkstemp),
 * the path returned; the test removes it. Exits the test if it cannot.
 */
#ifndef STICKSLIP_TEST_TEMP_FILE_H
#define STICKSLIP_TEST_TEMP_FILE_H

#include <stdio.h>
#include <stdlib.h>

static void write_temp_file(const char *prefix, const char *text, size_t len, char path[64])
{
    snprintf(path, 64, "/tmp/%s_XXXXXX", prefix);
    int fd = mkstemp(path);
    FILE *fp = fd >= 0 ? fdopen(fd, "wb") : NULL;
    if (!fp || fwrite(text, 1, len, fp) != len || fclose(fp) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(1);
    }
}

#endif
