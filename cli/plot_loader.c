/*
 * The program's side of the plotting module (plot_module.h): plot_render,
 * map_image_render and the depth pictures' renderers load stickslip-plot.so on their first call and draw
 * through it. The module is looked for beside the program (the build tree),
 * then at STICKSLIP_PLOT_MODULE_REL from the program's folder (installed),
 * the program's folder found through /proc/self/exe.
 */
#define _POSIX_C_SOURCE 200809L
#include "plot_module.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#ifndef STICKSLIP_PLOT_MODULE_REL
#define STICKSLIP_PLOT_MODULE_REL "../lib/stickslip"
#endif

#if defined(__SANITIZE_ADDRESS__)
/* Under LeakSanitizer (make asan): fontconfig's caches, filled when the cairo
 * devices draw text, and libltdl's handles of PLplot's drivers live as long
 * as the process; they are not leaks of ours. (In the program, not the
 * module: LeakSanitizer reads these before any module is loaded.) */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\nleak:libltdl.so\n"; }
const char *__lsan_default_options(void);
const char *__lsan_default_options(void) { return "print_suppressions=0"; }
#endif

static plot_host host = {
    PLOT_MODULE_ABI,        sizeof(plot_set),  sizeof(map_image), sizeof(cli_output), sizeof(depth_profiles),
    sizeof(depth_time),     sizeof(data_plot), sizeof(drive_plot), cli_fail,         cli_output_open,
    cli_output_commit,      cli_output_abort,  NULL, /* the page: set at loading */
};

/* The loaded module's functions, kept to the end of the process (never
 * unloaded: PLplot's drivers and fontconfig keep pointers into it). The
 * program draws from its main thread only. */
static const plot_module *loaded;

int cli_plot_module_require(void)
{
    if (loaded)
        return 0;
    char dir[4096];
    ssize_t n = readlink("/proc/self/exe", dir, sizeof dir - 1);
    if (n <= 0 || (size_t)n >= sizeof dir - 1)
        return cli_fail(CLI_EXIT_IO, "cannot draw: the program's own path is unknown (/proc/self/exe), so the "
                                     "plotting module " PLOT_MODULE_FILE " cannot be found");
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    char beside[4200], installed[4200];
    snprintf(beside, sizeof beside, "%s/" PLOT_MODULE_FILE, dir);
    snprintf(installed, sizeof installed, "%s/" STICKSLIP_PLOT_MODULE_REL "/" PLOT_MODULE_FILE, dir);
    const char *path = access(beside, F_OK) == 0 ? beside : access(installed, F_OK) == 0 ? installed : NULL;
    if (!path)
        return cli_fail(CLI_EXIT_IO, "cannot draw: the plotting module is missing (no %s, no %s; reinstall stickslip)",
                        beside, installed);
    void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char *why = dlerror();
        return cli_fail(CLI_EXIT_IO, "cannot draw: cannot load the plotting module %s: %s", path,
                        why ? why : "unknown error");
    }
    host.page = cli_page_options();
    plot_module_entry *entry;
    void *sym = dlsym(handle, PLOT_MODULE_ENTRY);
    memcpy(&entry, &sym, sizeof entry); /* ISO C: no cast between object and function pointers */
    const plot_module *m = entry ? entry(&host) : NULL;
    if (!m) {
        dlclose(handle);
        return cli_fail(CLI_EXIT_IO, "cannot draw: the plotting module %s is of another build of stickslip", path);
    }
    loaded = m;
    return 0;
}

int plot_render(const plot_set *set, plot_figure f, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render(set, f, fmt, path);
}

int map_image_render(const map_image *m, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render_map(m, fmt, path);
}

int depth_profiles_render(const depth_profiles *d, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render_profiles(d, fmt, path);
}

int data_plot_render(const data_plot *d, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render_data(d, fmt, path);
}

int depth_time_render(const depth_time *d, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render_depth_time(d, fmt, path);
}

int drive_plot_render(const drive_plot *d, plot_format fmt, const char *path)
{
    int st = cli_plot_module_require();
    return st ? st : loaded->render_drive(d, fmt, path);
}
