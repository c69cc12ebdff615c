/* The run.csv rows of spatial runs (run_view.c, mmsim serve --record-csv): per body the pose,
 * the desired position and the errors, the tensions, the disturbance wrench, the catenary groups. */
#include "cli/cli.h"
#include "cli/cli_catenary.h"
#include "cli/spatial_csv.h"
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>

#define RAD2DEG (180.0 / 3.14159265358979323846)

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

void cli_spatial_csv_header(FILE *f, const Robot *r) {
  fputs("t_s", f);
  for (int j = 0; j < r->n_bodies; j++) {
    const char *b = r->body[j].name;
    fprintf(f, ",%s.x_m,%s.y_m,%s.z_m,%s.qw,%s.qx,%s.qy,%s.qz,%s.roll_deg,%s.pitch_deg,%s.yaw_deg,"
               "%s.x_d_m,%s.y_d_m,%s.z_d_m,%s.pos_err_mm,%s.rot_err_deg",
            b, b, b, b, b, b, b, b, b, b, b, b, b, b, b);
  }
  for (int i = 0; i < r->n_cables; i++) fprintf(f, ",tau%d_N", i);
  static const char *const wrench[6] = {"F_x_N", "F_y_N", "F_z_N", "M_x_Nm", "M_y_Nm", "M_z_Nm"};
  for (int j = 0; j < r->n_bodies; j++)   /* the disturbance: [fx, fy, mz] in 2-D, all six in 3-D */
    for (int k = 0; k < 6; k++) if (r->dim == 3 || k < 2 || k == 5) fprintf(f, ",%s.%s", r->body[j].name, wrench[k]);
  catcsv_header(f, r);
  fputc('\n', f);
}

/* one run.csv row of fr; its 3-D errors (mm) and rotation errors (deg) per body into pe, re
 * (NULL: not kept) */
void cli_spatial_csv_write(FILE *f, const Robot *r, const SpatialFrame *fr, double *pe_out, double *re_out) {
  fprintf(f, "%.15g", fr->t);
  for (int j = 0; j < r->n_bodies; j++) {
    double eul[3], pe = norm3(fr->err_pos[j]) * 1e3, re = norm3(fr->err_rot[j]) * RAD2DEG;
    spatial_quat_to_euler(fr->q[j], eul);
    fprintf(f, ",%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g",
            fr->p[j][0], fr->p[j][1], fr->p[j][2], fr->q[j][0], fr->q[j][1], fr->q[j][2], fr->q[j][3],
            eul[0] * RAD2DEG, eul[1] * RAD2DEG, eul[2] * RAD2DEG, fr->p_des[j][0], fr->p_des[j][1], fr->p_des[j][2], pe, re);
    if (pe_out) pe_out[j] = pe;
    if (re_out) re_out[j] = re;
  }
  for (int i = 0; i < r->n_cables; i++) fprintf(f, ",%.15g", fr->tau[i]);
  for (int j = 0; j < r->n_bodies; j++)
    for (int k = 0; k < 6; k++) if (r->dim == 3 || k < 2 || k == 5) fprintf(f, ",%.15g", fr->F_ext[j][k]);
  catcsv_row(f, r, fr);
  fputc('\n', f);
}

int cli_spatial_csv_row(FILE *f, const Robot *r, const SpatialFrame *fr) {
  cli_spatial_csv_write(f, r, fr, NULL, NULL);
  return ferror(f) ? -1 : 0;
}
