/*
 * The work of map, sweep and ensemble as blocks handed out in turn
 * (cli/farm.c). One process: threads (OpenMP) take blocks dynamically and
 * hand their text over in block order. Under mpirun with more than one
 * rank (the environment says so: OMPI_COMM_WORLD_SIZE, PMI_SIZE), the MPI
 * module is loaded and rank 0 becomes the farm's master: it hands out
 * chunks of blocks to the other ranks as they ask (dynamic load balancing:
 * a chunk is as many blocks as the rank has threads), receives their text,
 * and writes it in block order; each worker rank computes its chunk with
 * its threads. The text of a block is the same whoever computes it, so the
 * output is the single process's byte for byte. Rank 0 only serves and
 * writes, polling without spinning; docs/scale.md models the cost.
 */
#ifndef STICKSLIP_CLI_FARM_H
#define STICKSLIP_CLI_FARM_H

#include <stddef.h>

typedef struct cli_farm {
    long first_block, n_blocks; /* blocks first_block .. n_blocks - 1 are computed */
    size_t block_room;          /* bytes a block's text may take */
    /* block b's text into text (block_room bytes); its length */
    size_t (*compute)(void *user, int thread, long b, char *text);
    /* in block order, in the single process or on rank 0; thread: the one
     * whose compute made the text (its state is still the block's), -1 when
     * another rank made it (the text is then followed by a NUL); non-zero stops the farm (an error already
     * reported: its exit status) */
    int (*emit)(void *user, int thread, long b, const char *text, size_t len);
    void *user;
    const char *label; /* the progress bar's, or NULL: none */
} cli_farm;

/* At the program's start: under mpirun with several ranks, loads the MPI
 * module and joins (0, or an exit status reported). */
int cli_farm_start(void);
/* At its end: tells waiting workers there is nothing more, leaves MPI. */
void cli_farm_end(void);
/* This process's rank (0 alone) and the number of ranks (1 alone). */
int cli_farm_rank(void);
int cli_farm_size(void);
/* Runs the blocks: 0, or the exit status of the emit that stopped it. On
 * a worker rank it computes what rank 0 hands out and returns 0. */
int cli_farm_run(const cli_farm *f);

#endif
