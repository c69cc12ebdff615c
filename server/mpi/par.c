/* par.h on Open MPI: MPI_COMM_WORLD, point-to-point messages between the manager and workers. */
#include "mpi/par.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { TAG_RUN = 1, TAG_RESULT = 2 };

#define RUN_SLOTS 1024              /* run indices on their way to the workers */

/* Sends that do not wait for the receiver: a blocking MPI_Send over shared memory can wait
 * until the other side calls MPI, and the other side is in the middle of a run. A worker has
 * two buffers for its results; the manager a pool of run indices on their way. */
struct ParSends {
  MPI_Request req[2];
  char *buf[2];
  size_t cap[2];
  int next;
  MPI_Request run_req[RUN_SLOTS];
  long run_index[RUN_SLOTS];
};

int par_launched(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_SIZE");
}

int par_start(ParWorld *w, int *argc, char ***argv, char *err, size_t errlen) {
  w->rank = 0;
  w->size = 1;
  w->mpi = 0;
  w->sends = NULL;
  if (!par_launched()) return 0;
  if (MPI_Init(argc, argv) != MPI_SUCCESS) {
    snprintf(err, errlen, "MPI_Init failed");
    return -1;
  }
  w->mpi = 1;
  if (!(w->sends = calloc(1, sizeof *w->sends))) {
    snprintf(err, errlen, "out of memory");
    MPI_Finalize();
    w->mpi = 0;
    return -1;
  }
  w->sends->req[0] = w->sends->req[1] = MPI_REQUEST_NULL;
  for (int k = 0; k < RUN_SLOTS; k++) w->sends->run_req[k] = MPI_REQUEST_NULL;
  MPI_Comm_rank(MPI_COMM_WORLD, &w->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w->size);
  return 0;
}

void par_stop(ParWorld *w) {
  if (w->sends) {
    MPI_Waitall(2, w->sends->req, MPI_STATUSES_IGNORE);
    MPI_Waitall(RUN_SLOTS, w->sends->run_req, MPI_STATUSES_IGNORE);
    free(w->sends->buf[0]);
    free(w->sends->buf[1]);
    free(w->sends);
    w->sends = NULL;
  }
  if (w->mpi) MPI_Finalize();
  w->mpi = 0;
}

/* wait for req, sleeping ns between tests (a blocking MPI call busy-polls a core) */
static int wait_sleeping(MPI_Request *req, long ns) {
  int done = 0;
  struct timespec ms = {0, ns};
  while (!done) {
    if (MPI_Test(req, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
    if (!done) nanosleep(&ms, NULL);
  }
  return 0;
}

int par_agree_max(const ParWorld *w, int rc) {
  int out = rc;
  MPI_Request req;
  if (!w->mpi) return rc;
  if (MPI_Iallreduce(&rc, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &req) != MPI_SUCCESS || wait_sleeping(&req, 1000000))
    return rc ? rc : 1;
  return out;
}

struct ParCounter {
  int mpi;
  long local;
  MPI_Win win;
  long *base;
};

ParCounter *par_counter_create(const ParWorld *w) {
  ParCounter *c = calloc(1, sizeof *c);
  if (!c || !w->mpi) return c;
  c->mpi = 1;
  MPI_Aint size = w->rank == 0 ? (MPI_Aint)sizeof(long) : 0;
  if (MPI_Win_allocate(size, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &c->base, &c->win) != MPI_SUCCESS) {
    free(c);
    return NULL;
  }
  if (w->rank == 0) *c->base = 0;
  MPI_Barrier(MPI_COMM_WORLD);   /* the zero is in place before anyone draws */
  return c;
}

long par_counter_next(ParCounter *c) {
  long one = 1, old = -1;
  if (!c->mpi) return c->local++;
  if (MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, c->win) != MPI_SUCCESS) return -1;
  int bad = MPI_Fetch_and_op(&one, &old, MPI_LONG, 0, 0, MPI_SUM, c->win) != MPI_SUCCESS;
  if (MPI_Win_unlock(0, c->win) != MPI_SUCCESS || bad) return -1;
  return old;
}

void par_counter_free(ParCounter *c) {
  if (c && c->mpi) MPI_Win_free(&c->win);
  free(c);
}

int par_group_create(const ParWorld *w, int color, ParGroup *g) {
  g->rank = 0;
  g->size = 1;
  g->comm = NULL;
  if (!w->mpi) return 0;
  MPI_Comm *comm = malloc(sizeof *comm);
  if (!comm || MPI_Comm_split(MPI_COMM_WORLD, color, w->rank, comm) != MPI_SUCCESS) return free(comm), -1;
  MPI_Comm_rank(*comm, &g->rank);
  MPI_Comm_size(*comm, &g->size);
  g->comm = comm;
  return 0;
}

void par_group_free(ParGroup *g) {
  if (g->comm) {
    MPI_Comm_free(g->comm);
    free(g->comm);
  }
  g->comm = NULL;
}

int par_group_bcast(const ParGroup *g, void *buf, size_t n) {
  if (!g->comm || g->size == 1) return 0;
  MPI_Request req;
  if (n > (size_t)(1 << 30) || MPI_Ibcast(buf, (int)n, MPI_BYTE, 0, *(MPI_Comm *)g->comm, &req) != MPI_SUCCESS) return -1;
  return wait_sleeping(&req, 50000);   /* 50 us: a member waits for the next evaluation */
}

int par_group_gather(const ParGroup *g, const void *in, void *out, size_t n) {
  if (!g->comm || g->size == 1) {
    if (out != in) memcpy(out, in, n);
    return 0;
  }
  if (n > (size_t)(1 << 30)) return -1;
  return MPI_Gather(in, (int)n, MPI_BYTE, out, (int)n, MPI_BYTE, 0, *(MPI_Comm *)g->comm) == MPI_SUCCESS ? 0 : -1;
}

int par_send_run(const ParWorld *w, int to, long index) {
  ParSends *q = w->sends;
  int k, done = 0;
  if (!w->mpi || !q) return -1;
  /* a free slot: a finished send's, or wait for any */
  if (MPI_Testany(RUN_SLOTS, q->run_req, &k, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
  for (int j = 0; k == MPI_UNDEFINED && j < RUN_SLOTS; j++)
    if (q->run_req[j] == MPI_REQUEST_NULL) k = j;
  if (k == MPI_UNDEFINED && MPI_Waitany(RUN_SLOTS, q->run_req, &k, MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
  q->run_index[k] = index;
  return MPI_Isend(&q->run_index[k], 1, MPI_LONG, to, TAG_RUN, MPI_COMM_WORLD, &q->run_req[k]) == MPI_SUCCESS ? 0 : -1;
}

int par_recv_run(const ParWorld *w, long *index) {
  if (!w->mpi) return -1;
  return MPI_Recv(index, 1, MPI_LONG, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS ? 0 : -1;
}

int par_send_result(const ParWorld *w, const char *text, size_t len) {
  ParSends *q = w->sends;
  if (!w->mpi || !q || len > (size_t)(1 << 30)) return -1;
  int k = q->next;
  /* the send two results ago used this buffer: long done, normally */
  if (MPI_Wait(&q->req[k], MPI_STATUS_IGNORE) != MPI_SUCCESS) return -1;
  if (q->cap[k] < len) {
    char *b = realloc(q->buf[k], len);
    if (!b) return -1;
    q->buf[k] = b;
    q->cap[k] = len;
  }
  memcpy(q->buf[k], text, len);
  q->next ^= 1;
  return MPI_Isend(q->buf[k], (int)len, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD, &q->req[k]) == MPI_SUCCESS ? 0 : -1;
}

int par_recv_result(const ParWorld *w, int block, int *from, char *buf, size_t cap) {
  MPI_Status st;
  int flag = 1, n;
  if (!w->mpi) return 0;          /* one process: nobody to hear from */
  if (block ? MPI_Probe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &st)
            : MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &st))
    return -1;
  if (!flag) return 0;
  if (MPI_Get_count(&st, MPI_CHAR, &n) != MPI_SUCCESS || n < 0 || (size_t)n >= cap) return -1;
  if (MPI_Recv(buf, n, MPI_CHAR, st.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE) != MPI_SUCCESS)
    return -1;
  buf[n] = '\0';
  *from = st.MPI_SOURCE;
  return 1;
}
