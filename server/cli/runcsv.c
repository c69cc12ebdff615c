/* The run.csv row format (runcsv.h), shared by `mmsim run` and `mmsim serve --record-csv`. */
#include "cli/runcsv.h"

#include <math.h>

#define DEG (180.0 / M_PI)

const char runcsv_header[] =
  "t_s,x_G_m,y_G_m,phi_deg,x_G_d_m,y_G_d_m,phi_d_deg,"
  "x_g_m,y_g_m,psi_deg,x_g_d_m,y_g_d_m,psi_d_deg,"
  "tau_A1_N,tau_A2_N,tau_A3_N,tau_A4_N,tau_a1_N,tau_a2_N,tau_a3_N,tau_a4_N,"
  "F_Dx_N,F_Dy_N,tau_D_Nm,F_dx_N,F_dy_N,tau_d_Nm\n";

void runcsv_row(const SimFrame *fr, double row[RUNCSV_NCOL]) {
  row[RUNCSV_T] = fr->t;
  for (int k = 0; k < 3; k++) {
    double s = k == 2 ? DEG : 1.0;
    row[RUNCSV_X + k] = s * fr->q[k];
    row[RUNCSV_XD + k] = s * fr->q_des[k];
    row[RUNCSV_MX + k] = s * fr->q[3 + k];
    row[RUNCSV_MXD + k] = s * fr->q_des[3 + k];
    row[RUNCSV_FD + k] = fr->F_D[k];
    row[RUNCSV_Fd + k] = fr->F_d[k];
  }
  for (int i = 0; i < MODEL_NC; i++) {
    row[RUNCSV_TAU_A + i] = fr->tau[i];
    row[RUNCSV_TAU_a + i] = fr->tau[MODEL_NC + i];
  }
}

int runcsv_write_row(FILE *f, const double row[RUNCSV_NCOL]) {
  for (int c = 0; c < RUNCSV_NCOL; c++)
    if (fprintf(f, c ? ",%.15g" : "%.15g", row[c]) < 0) return -1;
  return fputc('\n', f) == EOF ? -1 : 0;
}
