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

/* The largest rc over all ranks (each rank passes its own), so that all ranks stop together.
 * A rank that arrives first sleeps (1 ms polls) rather than spinning, so that on a shared
 * machine it does not take a core from a rank still working. */
int par_agree_max(const ParWorld *w, int rc);

/* A counter on rank 0 that every rank draws from (MPI one-sided fetch-and-add): work handed
 * to whichever rank asks first. Without MPI a plain counter. Collective create and free. */
typedef struct ParCounter ParCounter;
ParCounter *par_counter_create(const ParWorld *w);
/* the counter's value before adding 1 (0, 1, 2 ... over all callers); -1 on an error */
long par_counter_next(ParCounter *c);
void par_counter_free(ParCounter *c);

/* The ranks split into groups (MPI_Comm_split by color, ordered by world rank); the group's
 * rank 0 leads. Without MPI a group of one. Collective create and free. */
typedef struct ParGroup {
  int rank, size;
  void *comm;                 /* MPI_Comm, NULL without MPI */
} ParGroup;
int par_group_create(const ParWorld *w, int color, ParGroup *g);
void par_group_free(ParGroup *g);
/* n bytes from the leader to every member (who sleep 50 us between polls while waiting) */
int par_group_bcast(const ParGroup *g, void *buf, size_t n);
/* every member's n bytes at in, one after the other in group-rank order, into out on the
 * leader (size * n bytes; out may be NULL elsewhere) */
int par_group_gather(const ParGroup *g, const void *in, void *out, size_t n);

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
