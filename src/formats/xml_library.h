/*
 * Internal: libxml2, loaded when a file needs it (src/formats/xml_library.c).
 * The program must not load libxml2 (and the ICU it brings) at every
 * start, so the few calls the WITSML reader makes are looked up with
 * dlopen/dlsym on first use; its types come from libxml2's own headers.
 * The reader walks the parsed tree through its public structures, so no
 * call allocates what the caller must free with xmlFree.
 */
#ifndef STICKSLIP_XML_LIBRARY_H
#define STICKSLIP_XML_LIBRARY_H

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include "stickslip/core/status.h"

typedef struct ss_xml_library {
    xmlDocPtr (*read_file)(const char *path, const char *encoding, int options);
    void (*free_doc)(xmlDocPtr doc);
    const xmlError *(*last_error)(void);
    void (*reset_last_error)(void);
} ss_xml_library;

/* libxml2's calls (loaded once per process, initialised for threads);
 * SS_ERR_IO when libxml2 cannot be loaded. */
int ss_xml_library_get(const ss_xml_library **out, ss_error *err);

#endif
