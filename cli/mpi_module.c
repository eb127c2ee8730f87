/*
 * The MPI module (mpi_module.h): Open MPI's (or any MPI's) point-to-point
 * calls on MPI_COMM_WORLD for the task farm, as stickslip-mpi.so. Messages
 * are bytes (MPI_BYTE); a length beyond INT_MAX is refused.
 */
#include "mpi_module.h"

#include <limits.h>
#include <mpi.h>

static int init(int *rank, int *size)
{
    int provided = 0;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return -1;
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    return 0;
}

static void finalize(void)
{
    MPI_Finalize();
}

static int send(int dest, int tag, const void *buf, size_t len)
{
    if (len > (size_t)INT_MAX)
        return -1;
    return MPI_Send(buf, (int)len, MPI_BYTE, dest, tag, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

static int poll(int *source, int *tag, size_t *len)
{
    int flag = 0, count = 0;
    MPI_Status st;
    if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag)
        return 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    *source = st.MPI_SOURCE;
    *tag = st.MPI_TAG;
    *len = (size_t)count;
    return 1;
}

static int recv(int source, int tag, void *buf, size_t len)
{
    if (len > (size_t)INT_MAX)
        return -1;
    return MPI_Recv(buf, (int)len, MPI_BYTE, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS ? 0 : -1;
}

static void abort_all(int code)
{
    MPI_Abort(MPI_COMM_WORLD, code);
}

static const mpi_module module = {MPI_MODULE_ABI, init, finalize, send, poll, recv, abort_all};

/* the one symbol the module exports (it is built with hidden visibility) */
__attribute__((visibility("default"))) const mpi_module *stickslip_mpi_module(void);
const mpi_module *stickslip_mpi_module(void)
{
    return &module;
}
