/* The run.csv row format (runcsv.h), shared by `mmsim run` and `mmsim serve --record-csv`. */
#include "cli/runcsv.h"

#include <math.h>

#define DEG (180.0 / M_PI)

const char runcsv_header[] =
  "t_s,x_G_m,y_G_m,phi_deg,x_G_d_m,y_G_d_m,phi_d_deg,"
  "x_g_m,y_g_m,psi_deg,x_g_d_m,y_g_d_m,psi_d_deg,"
  "tau_A1_N,tau_A2_N,tau_A3_N,tau_A4_N,tau_a1_N,tau_a2_N,tau_a3_N,tau_a4_N,"
  "F_Dx_N,F_Dy_N,tau_D_Nm,F_dx_N,F_dy_N,tau_d_Nm\n";

/* the angle about z of a unit quaternion [w, x, y, z] of a rotation about z */
static double yaw(const double q[4]) { return 2.0 * atan2(q[3], q[0]); }

void runcsv_row_spatial(const Robot *r, const SpatialFrame *fr, double row[RUNCSV_NCOL]) {
  static const int col[2][2] = {{RUNCSV_X, RUNCSV_XD}, {RUNCSV_MX, RUNCSV_MXD}}, tau_col[2] = {RUNCSV_TAU_A, RUNCSV_TAU_a},
                   F_col[2] = {RUNCSV_FD, RUNCSV_Fd};
  int n_tau[2] = {0, 0};
  for (int c = 0; c < RUNCSV_NCOL; c++) row[c] = 0.0;
  row[RUNCSV_T] = fr->t;
  for (int j = 0; j < 2 && j < r->n_bodies; j++) {
    const double now[3] = {fr->p[j][0], fr->p[j][1], DEG * yaw(fr->q[j])},
                 des[3] = {fr->p_des[j][0], fr->p_des[j][1], DEG * yaw(fr->q_des[j])},
                 F[3] = {fr->F_ext[j][0], fr->F_ext[j][1], fr->F_ext[j][5]};
    for (int k = 0; k < 3; k++) {
      row[col[j][0] + k] = now[k];
      row[col[j][1] + k] = des[k];
      row[F_col[j] + k] = F[k];
    }
  }
  for (int i = 0; i < r->n_cables; i++) {
    int j = r->cable[i].body;
    if (j < 2 && n_tau[j] < MODEL_NC) row[tau_col[j] + n_tau[j]++] = fr->tau[i];
  }
}

int runcsv_write_row(FILE *f, const double row[RUNCSV_NCOL]) {
  for (int c = 0; c < RUNCSV_NCOL; c++)
    if (fprintf(f, c ? ",%.15g" : "%.15g", row[c]) < 0) return -1;
  return fputc('\n', f) == EOF ? -1 : 0;
}
