/* par.h on Open MPI: MPI_COMM_WORLD, point-to-point messages between the manager and workers. */
#include "mpi/par.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

enum { TAG_RUN = 1, TAG_RESULT = 2 };

int par_launched(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_SIZE");
}

int par_start(ParWorld *w, int *argc, char ***argv, char *err, size_t errlen) {
  w->rank = 0;
  w->size = 1;
  w->mpi = 0;
  if (!par_launched()) return 0;
  if (MPI_Init(argc, argv) != MPI_SUCCESS) {
    snprintf(err, errlen, "MPI_Init failed");
    return -1;
  }
  w->mpi = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &w->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w->size);
  return 0;
}

void par_stop(ParWorld *w) {
  if (w->mpi) MPI_Finalize();
  w->mpi = 0;
}

int par_agree_max(const ParWorld *w, int rc) {
  int out = rc;
  if (w->mpi && MPI_Allreduce(&rc, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS) return rc ? rc : 1;
  return out;
}

int par_send_run(const ParWorld *w, int to, long index) {
  if (!w->mpi) return -1;
  return MPI_Send(&index, 1, MPI_LONG, to, TAG_RUN, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
}

int par_recv_run(const ParWorld *w, long *index) {
  if (!w->mpi) return -1;
  return MPI_Recv(index, 1, MPI_LONG, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS ? 0 : -1;
}

int par_send_result(const ParWorld *w, const char *text, size_t len) {
  if (!w->mpi || len > (size_t)(1 << 30)) return -1;
  return MPI_Send(text, (int)len, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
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
