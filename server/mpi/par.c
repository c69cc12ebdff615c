/* par.h on Open MPI: MPI_COMM_WORLD, point-to-point messages between the manager and workers. */
#include "mpi/par.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

int par_agree_max(const ParWorld *w, int rc) {
  int out = rc;
  if (w->mpi && MPI_Allreduce(&rc, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS) return rc ? rc : 1;
  return out;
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
