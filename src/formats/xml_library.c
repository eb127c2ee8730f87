/*
 * libxml2 on first use (src/formats/xml_library.h): dlopen of its shared
 * library under its Debian soname, dlsym of the calls the WITSML reader
 * needs, and xmlInitParser once (pthread_once), before any thread parses.
 * The handle stays open for the life of the process: a table loaded late,
 * never changed after.
 */
#include "formats/xml_library.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"

static pthread_once_t xml_once = PTHREAD_ONCE_INIT;
static ss_xml_library xml_calls; /* written once by load_xml, before any reader sees it */
static int xml_ready;
static char xml_why[160];

static void load_xml(void)
{
    static const char *const names[] = {"libxml2.so.2", "libxml2.so"};
    void *h = NULL;
    for (size_t i = 0; !h && i < sizeof names / sizeof names[0]; i++)
        h = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(xml_why, sizeof xml_why, "%.150s", e ? e : "not found");
        return;
    }
    void (*init)(void) = NULL;
    /* object pointers to function pointers: POSIX dlsym's documented use */
    *(void **)&init = dlsym(h, "xmlInitParser");
    *(void **)&xml_calls.read_file = dlsym(h, "xmlReadFile");
    *(void **)&xml_calls.free_doc = dlsym(h, "xmlFreeDoc");
    *(void **)&xml_calls.last_error = dlsym(h, "xmlGetLastError");
    *(void **)&xml_calls.reset_last_error = dlsym(h, "xmlResetLastError");
    if (!init || !xml_calls.read_file || !xml_calls.free_doc || !xml_calls.last_error ||
        !xml_calls.reset_last_error) {
        snprintf(xml_why, sizeof xml_why, "a libxml2 without xmlReadFile, xmlFreeDoc or xmlGetLastError");
        return;
    }
    init();
    xml_ready = 1;
}

int ss_xml_library_get(const ss_xml_library **out, ss_error *err)
{
    pthread_once(&xml_once, load_xml);
    *out = xml_ready ? &xml_calls : NULL;
    if (!xml_ready)
        return ss_error_set(err, SS_ERR_IO, "", "cannot load libxml2 to read WITSML (%s; Debian: libxml2)", xml_why);
    return SS_OK;
}
