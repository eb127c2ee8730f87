/*
 * The block farm (farm.h): the OpenMP loop over blocks with ordered hand-
 * over in one process, and the MPI master and workers over the MPI module
 * (mpi_module.h), loaded with dlopen only under mpirun. Messages: a worker
 * sends REQUEST (its thread count) once, then RESULT (the chunk's first
 * block, count, lengths and texts) which also asks for more; the master
 * answers TASK (first block, count; count 0: stop).
 */
#define _POSIX_C_SOURCE 200809L /* nanosleep, readlink */
#include "farm.h"

#include <dlfcn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli.h"
#include "mpi_module.h"

#ifndef STICKSLIP_MPI_MODULE_REL
#define STICKSLIP_MPI_MODULE_REL "../lib/stickslip"
#endif

enum { TAG_REQUEST = 1, TAG_TASK = 2, TAG_RESULT = 3 };

/* The process's place in the run: set once at the start, before any thread. */
static const mpi_module *mpi;
static int rank, size = 1, farm_ran;

int cli_farm_rank(void)
{
    return rank;
}

int cli_farm_size(void)
{
    return size;
}

static long env_size(void)
{
    static const char *const names[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const char *v = getenv(names[i]);
        if (v && *v)
            return strtol(v, NULL, 10);
    }
    return 1;
}

int cli_farm_start(void)
{
    if (env_size() <= 1)
        return 0;
    char dir[4096];
    ssize_t n = readlink("/proc/self/exe", dir, sizeof dir - 1);
    if (n <= 0 || (size_t)n >= sizeof dir - 1)
        return cli_fail(CLI_EXIT_IO, "mpirun: the program's own path is unknown (/proc/self/exe)");
    dir[n] = '\0';
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    char beside[4200], installed[4200];
    snprintf(beside, sizeof beside, "%s/" MPI_MODULE_FILE, dir);
    snprintf(installed, sizeof installed, "%s/" STICKSLIP_MPI_MODULE_REL "/" MPI_MODULE_FILE, dir);
    const char *path = access(beside, F_OK) == 0 ? beside : access(installed, F_OK) == 0 ? installed : NULL;
    if (!path)
        return cli_fail(CLI_EXIT_INPUT, "mpirun: this stickslip was built without MPI (no %s): build it where "
                        "mpicc exists (scripts/install-deps.sh --mpi), or run it alone", MPI_MODULE_FILE);
    /* global: Open MPI's own components resolve their symbols in libmpi */
    void *h = dlopen(path, RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
        const char *why = dlerror();
        return cli_fail(CLI_EXIT_IO, "mpirun: cannot load %s: %s", path, why ? why : "unknown error");
    }
    mpi_module_entry *entry;
    void *sym = dlsym(h, MPI_MODULE_ENTRY);
    memcpy(&entry, &sym, sizeof entry);
    const mpi_module *m = entry ? entry() : NULL;
    if (!m || m->abi != MPI_MODULE_ABI)
        return cli_fail(CLI_EXIT_IO, "mpirun: %s is of another build of stickslip", path);
    if (m->init(&rank, &size))
        return cli_fail(CLI_EXIT_IO, "mpirun: MPI_Init_thread failed");
    mpi = m;
    return 0;
}

/* A short sleep between polls: the master waits without taking a core. */
static void nap(void)
{
    struct timespec ts = {0, 200000}; /* 0.2 ms */
    nanosleep(&ts, NULL);
}

/* Waits for a message from any rank: its source, tag and length. */
static void wait_message(int *source, int *tag, size_t *len)
{
    while (!mpi->poll(source, tag, len))
        nap();
}

void cli_farm_end(void)
{
    if (!mpi)
        return;
    if (!farm_ran) {
        /* nothing was farmed (an error before it, or a command that farms
         * nothing): each worker asks once and is told to stop */
        if (rank == 0) {
            int64_t stop[2] = {0, 0};
            for (int k = 1; k < size; k++) {
                int src, tag;
                size_t len;
                wait_message(&src, &tag, &len);
                char *buf = malloc(len ? len : 1);
                mpi->recv(src, tag, buf, len);
                free(buf);
                mpi->send(src, TAG_TASK, stop, sizeof stop);
            }
        } else {
            int32_t threads = 1;
            int64_t task[2];
            mpi->send(0, TAG_REQUEST, &threads, sizeof threads);
            mpi->recv(0, TAG_TASK, task, sizeof task);
        }
    }
    mpi->finalize();
    mpi = NULL;
}

static int threads_here(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

/* The progress bar, redrawn when its percentage changes. */
static void progress(const cli_farm *f, long done, long total, int *shown)
{
    int percent = (int)(100 * done / total);
    if (f->label && percent != *shown) {
        *shown = percent;
        cli_progress(f->label, done, total);
    }
}

/* One process: threads take blocks; the text goes out in block order. */
static int run_local(const cli_farm *f)
{
    int threads = threads_here();
    char **text = calloc((size_t)threads, sizeof *text);
    int st = text ? 0 : cli_fail(CLI_EXIT_IO, "out of memory");
    for (int t = 0; !st && t < threads; t++)
        if (!(text[t] = malloc(f->block_room)))
            st = cli_fail(CLI_EXIT_IO, "out of memory");
    int stop = st, shown = -1;
    long total = f->n_blocks - f->first_block;
#pragma omp parallel for ordered schedule(dynamic, 1)
    for (long b = f->first_block; b < f->n_blocks; b++) {
        int t = 0;
#ifdef _OPENMP
        t = omp_get_thread_num();
#endif
        int skip;
#pragma omp atomic read
        skip = stop;
        size_t len = skip ? 0 : f->compute(f->user, t, b, text[t]);
#pragma omp ordered
        {
            if (!stop) {
                int e = f->emit(f->user, t, b, text[t], len);
                if (e) {
#pragma omp atomic write
                    stop = e;
                }
                progress(f, b - f->first_block + 1, total, &shown);
            }
        }
    }
    for (int t = 0; text && t < threads; t++)
        free(text[t]);
    free(text);
    return stop;
}

/* A worker rank: asks, computes each chunk with its threads, sends it back. */
static int run_worker(const cli_farm *f)
{
    int32_t threads = (int32_t)threads_here();
    if (mpi->send(0, TAG_REQUEST, &threads, sizeof threads))
        return CLI_EXIT_IO;
    size_t room = (size_t)threads * f->block_room;
    char *text = malloc(room), *packet = malloc(16 + 8 * (size_t)threads + room);
    size_t *len = malloc((size_t)threads * sizeof *len);
    if (!text || !packet || !len)
        mpi->abort(CLI_EXIT_IO);
    for (;;) {
        int64_t task[2];
        if (mpi->recv(0, TAG_TASK, task, sizeof task))
            mpi->abort(CLI_EXIT_IO);
        if (task[1] == 0)
            break;
        long first = (long)task[0], count = (long)task[1];
#pragma omp parallel for schedule(dynamic, 1)
        for (long k = 0; k < count; k++) {
            int t = 0;
#ifdef _OPENMP
            t = omp_get_thread_num();
#endif
            (void)t;
            len[k] = f->compute(f->user, (int)k, first + k, text + (size_t)k * f->block_room);
        }
        /* first, count, the lengths, then the texts one after another */
        int64_t head[2] = {first, count};
        memcpy(packet, head, sizeof head);
        size_t at = 16 + 8 * (size_t)count;
        for (long k = 0; k < count; k++) {
            uint64_t l = len[k];
            memcpy(packet + 16 + 8 * (size_t)k, &l, 8);
            memcpy(packet + at, text + (size_t)k * f->block_room, len[k]);
            at += len[k];
        }
        if (mpi->send(0, TAG_RESULT, packet, at))
            mpi->abort(CLI_EXIT_IO);
    }
    free(text);
    free(packet);
    free(len);
    return 0;
}

/* Rank 0: hands out chunks as workers ask, writes the text in order. */
static int run_master(const cli_farm *f)
{
    long n = f->n_blocks, next = f->first_block, next_emit = f->first_block;
    char **pending = calloc((size_t)(n > 0 ? n : 1), sizeof *pending);
    size_t *pending_len = calloc((size_t)(n > 0 ? n : 1), sizeof *pending_len);
    if (!pending || !pending_len)
        mpi->abort(CLI_EXIT_IO);
    int active = size - 1, st = 0, shown = -1;
    long total = n - f->first_block;
    while (active > 0) {
        int src, tag;
        size_t len;
        wait_message(&src, &tag, &len);
        char *buf = malloc(len ? len : 1);
        if (!buf || mpi->recv(src, tag, buf, len))
            mpi->abort(CLI_EXIT_IO);
        int32_t threads = 1;
        if (tag == TAG_REQUEST) {
            memcpy(&threads, buf, sizeof threads);
        } else if (tag == TAG_RESULT) {
            int64_t head[2];
            memcpy(head, buf, sizeof head);
            size_t at = 16 + 8 * (size_t)head[1];
            for (long k = 0; k < head[1]; k++) {
                uint64_t l;
                memcpy(&l, buf + 16 + 8 * (size_t)k, 8);
                long b = (long)head[0] + k;
                pending[b] = malloc(l + 1);
                if (!pending[b])
                    mpi->abort(CLI_EXIT_IO);
                memcpy(pending[b], buf + at, l);
                pending[b][l] = '\0'; /* the writer may read it as a string */
                pending_len[b] = l;
                at += l;
            }
            threads = (int32_t)head[1]; /* a chunk as big as the last */
            while (next_emit < n && pending[next_emit]) {
                if (!st)
                    st = f->emit(f->user, -1, next_emit, pending[next_emit], pending_len[next_emit]);
                free(pending[next_emit]);
                pending[next_emit] = NULL;
                next_emit++;
                if (!st)
                    progress(f, next_emit - f->first_block, total, &shown);
            }
        }
        free(buf);
        int64_t task[2] = {next, 0};
        if (!st && next < n) {
            long count = threads > 0 ? threads : 1;
            count = next + count <= n ? count : n - next;
            task[1] = count;
            next += count;
        }
        if (task[1] == 0)
            active--;
        mpi->send(src, TAG_TASK, task, sizeof task);
    }
    for (long b = 0; b < n; b++)
        free(pending[b]);
    free(pending);
    free(pending_len);
    return st;
}

int cli_farm_run(const cli_farm *f)
{
    if (!mpi)
        return run_local(f);
    farm_ran = 1;
    return rank == 0 ? run_master(f) : run_worker(f);
}
