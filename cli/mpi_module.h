/*
 * The program's MPI (cli/mpi_module.c, built as stickslip-mpi.so when MPI
 * is found, STICKSLIP_MPI): the few point-to-point calls the task farm
 * (cli/farm.c) makes, behind a table, so that only a run under mpirun loads
 * Open MPI; every other start of the program is as fast as before.
 */
#ifndef STICKSLIP_CLI_MPI_MODULE_H
#define STICKSLIP_CLI_MPI_MODULE_H

#include <stddef.h>

#define MPI_MODULE_ABI 1
#define MPI_MODULE_FILE "stickslip-mpi.so"
#define MPI_MODULE_ENTRY "stickslip_mpi_module"

typedef struct mpi_module {
    int abi;
    /* MPI_Init_thread (funneled: only the calling thread talks); 0 or an error */
    int (*init)(int *rank, int *size);
    void (*finalize)(void);
    /* blocking send of len bytes with a tag */
    int (*send)(int dest, int tag, const void *buf, size_t len);
    /* a message waiting from any rank? 1 with its source, tag and length, 0 none */
    int (*poll)(int *source, int *tag, size_t *len);
    /* the message `poll` announced (or the next from source with tag, waiting for it) */
    int (*recv)(int source, int tag, void *buf, size_t len);
    /* MPI_Abort of every rank */
    void (*abort)(int code);
} mpi_module;

typedef const mpi_module *mpi_module_entry(void);

#endif
