/* The processes of a sweep: the only module that calls MPI (Open MPI). Under mpirun (or another
 * MPI launcher) they are the ranks of MPI_COMM_WORLD, rank 0 the manager; otherwise there is one
 * process and MPI is never initialized. Why not always MPI_Init: Open MPI can start a
 * "singleton" without mpirun, but that spawns a runtime daemon, needs the allow-run-as-root
 * switches as root and adds start-up time to every one-process sweep; a plain process needs
 * none of it. Whether we were launched is read from the launcher's environment
 * (OMPI_COMM_WORLD_SIZE from Open MPI's mpirun, PMIX_RANK or PMI_SIZE from others).
 *
 * Messages: the manager sends a worker run indices (-1: stop); a worker sends back one text
 * (the finished run's CSV row). Every call returns 0 ok, -1 on an MPI error. */
#ifndef MMSIM_PAR_H
#define MMSIM_PAR_H

#include <stddef.h>

typedef struct ParSends ParSends;

typedef struct ParWorld {
  int rank, size;             /* 0 and 1 without MPI */
  int mpi;                    /* 1 if MPI_Init was called */
  ParSends *sends;            /* a worker's results on their way (par.c) */
} ParWorld;

/* 1 if the environment says an MPI launcher started this process. */
int par_launched(void);

/* MPI_Init when launched (else one process); -1 with err. */
int par_start(ParWorld *w, int *argc, char ***argv, char *err, size_t errlen);
/* Wait for the sends on their way, then MPI_Finalize, when started with MPI. */
void par_stop(ParWorld *w);

/* The largest rc over all ranks (each rank passes its own), so that all ranks stop together. */
int par_agree_max(const ParWorld *w, int rc);

/* Manager: send run index (or -1: stop) to rank `to`. */
int par_send_run(const ParWorld *w, int to, long index);
/* Worker: wait for the next run index from the manager (-1: stop). */
int par_recv_run(const ParWorld *w, long *index);

/* Worker: send the text of a finished run (len bytes) to the manager. The text is copied and
 * sent without waiting for the manager to take it (two sends may be on their way), so the
 * worker goes on with its next run; par_stop waits for them. */
int par_send_result(const ParWorld *w, const char *text, size_t len);
/* Manager: a result if one has arrived (block = 0) or when one arrives (block = 1). Returns 1
 * with the sender in *from and the text in buf (NUL-terminated, at most cap - 1 bytes), 0 if
 * none was waiting, -1 on an error or a text longer than cap - 1. */
int par_recv_result(const ParWorld *w, int block, int *from, char *buf, size_t cap);

#endif
