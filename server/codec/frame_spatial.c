/* Server messages of robot files (issue 14): the robot of every hello, and the state frames of
 * spatial rooms (protocol/README.md, "Robots and spatial rooms"). Same writer as frame_json.c:
 * snprintf into the caller's buffer, no allocation. */
#include "codec/frame_out.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

static void put_exact(Out *o, const double *v, int n) {
  put(o, "[", 1);
  for (int i = 0; i < n; i++) putf(o, i ? ",%.17g" : "%.17g", v[i]);
  put(o, "]", 1);
}

void codec_put_robot(Out *o, const Robot *given, const ModelParams *p) {
  Robot paper;
  const Robot *r = given;
  if (!r) {
    robot_from_params(p, &paper);
    r = &paper;
  }
  int d = r->dim;
  puts_(o, "{\"name\":");
  put_str(o, r->name);
  putf(o, ",\"dim\":%d,\"gravity\":", d);
  put_nums(o, r->gravity, d, 1.0);
  puts_(o, ",\"bodies\":[");
  for (int j = 0; j < r->n_bodies; j++) {
    const RobotBody *b = &r->body[j];
    puts_(o, j ? ",{\"name\":" : "{\"name\":");
    put_str(o, b->name);
    puts_(o, ",\"mass\":");
    put_num(o, b->mass);
    puts_(o, ",\"inertia\":");
    if (d == 2) {
      put_num(o, b->inertia[8]);
    } else {
      put(o, "[", 1);
      for (int i = 0; i < 3; i++) {
        if (i) put(o, ",", 1);
        put_exact(o, b->inertia + 3 * i, 3);
      }
      put(o, "]", 1);
    }
    puts_(o, ",\"position\":");
    put_exact(o, b->p0, d);
    if (d == 3) {
      puts_(o, ",\"orientation\":");
      put_exact(o, b->q0, 4);
    }
    put(o, "}", 1);
  }
  puts_(o, "],\"cables\":[");
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double lim[2] = {c->tau_min, c->tau_max};
    puts_(o, i ? ",{\"anchor\":" : "{\"anchor\":");
    put_str(o, c->anchor == ROBOT_GROUND ? "ground" : r->body[c->anchor].name);
    puts_(o, ",\"anchor_point\":");
    put_exact(o, c->A0, d);
    puts_(o, ",\"body\":");
    put_str(o, r->body[c->body].name);
    puts_(o, ",\"point\":");
    put_exact(o, c->B0, d);
    puts_(o, ",\"density\":");
    put_num(o, c->rho);
    puts_(o, ",\"tension_limits\":");
    put_nums(o, lim, 2, 1.0);
    put(o, "}", 1);
  }
  puts_(o, "],\"loads\":[");
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    puts_(o, l ? ",{\"body\":" : "{\"body\":");
    put_str(o, r->body[ld->body].name);
    puts_(o, ",\"point\":");
    put_exact(o, ld->point, d);
    puts_(o, ",\"force\":");
    put_exact(o, ld->force, d);
    put(o, "}", 1);
  }
  puts_(o, "]}");
}

/* ---- spatial rooms (protocol/README.md, "Spatial rooms") ---------------------------------- */

/* {"name":..,"p":[3],"q":[4],"euler_deg":[3],"v":[3],"w":[3],"p_des":[3],"q_des":[4],
 *  "err_mm":..,"rot_err_deg":..} of body j */
static void put_body(Out *o, const Robot *r, const SpatialFrame *f, int j) {
  double eul[3], e2 = 0, r2 = 0;
  spatial_quat_to_euler(f->q[j], eul);
  for (int k = 0; k < 3; k++) {
    e2 += f->err_pos[j][k] * f->err_pos[j][k];
    r2 += f->err_rot[j][k] * f->err_rot[j][k];
  }
  puts_(o, "{\"name\":");
  put_str(o, r->body[j].name);
  puts_(o, ",\"p\":");
  put_nums(o, f->p[j], 3, 1.0);
  puts_(o, ",\"q\":");
  put_nums(o, f->q[j], 4, 1.0);
  puts_(o, ",\"euler_deg\":");
  put_nums(o, eul, 3, RAD2DEG);
  puts_(o, ",\"v\":");
  put_nums(o, f->v[j], 3, 1.0);
  puts_(o, ",\"w\":");
  put_nums(o, f->w[j], 3, 1.0);
  puts_(o, ",\"p_des\":");
  put_nums(o, f->p_des[j], 3, 1.0);
  puts_(o, ",\"q_des\":");
  put_nums(o, f->q_des[j], 4, 1.0);
  puts_(o, ",\"err_mm\":");
  put_num(o, 1e3 * sqrt(e2));
  puts_(o, ",\"rot_err_deg\":");
  put_num(o, RAD2DEG * sqrt(r2));
  put(o, "}", 1);
}

int codec_encode_spatial_state(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m) {
  Out o = out_init(buf, cap);
  int nc = r->n_cables;
  putf(&o, "{\"type\":\"state\",\"seq\":%llu,\"t\":", (unsigned long long)m->seq);
  put_num(&o, f->t);
  puts_(&o, ",\"wall_time\":");
  putf(&o, "%.6f", m->wall_time);
  putf(&o, ",\"paused\":%s,\"failed\":%s,\"time_scale\":", m->paused ? "true" : "false", f->failed ? "true" : "false");
  put_num(&o, m->time_scale);
  puts_(&o, ",\"rtf\":");
  put_num(&o, m->rtf);
  puts_(&o, ",\"bodies\":[");
  for (int j = 0; j < r->n_bodies; j++) {
    if (j) put(&o, ",", 1);
    put_body(&o, r, f, j);
  }
  puts_(&o, "],\"cables\":{\"A\":[");
  for (int i = 0; i < nc; i++) {
    if (i) put(&o, ",", 1);
    put_nums(&o, f->A[i], 3, 1.0);
  }
  puts_(&o, "],\"B\":[");
  for (int i = 0; i < nc; i++) {
    if (i) put(&o, ",", 1);
    put_nums(&o, f->B[i], 3, 1.0);
  }
  puts_(&o, "],\"length\":");
  put_nums(&o, f->L, nc, 1.0);
  puts_(&o, ",\"tension\":");
  put_nums(&o, f->tau, nc, 1.0);
  puts_(&o, ",\"tension_cmd\":");
  put_nums(&o, f->tau_cmd, nc, 1.0);
  puts_(&o, ",\"saturated\":");
  put_bools(&o, f->saturated, nc);
  puts_(&o, ",\"push\":");
  put_bools(&o, f->push, nc);
  putf(&o, ",\"infeasible\":%s},\"disturbance\":{\"F_ext\":[", f->infeasible ? "true" : "false");
  for (int j = 0; j < r->n_bodies; j++) {
    if (j) put(&o, ",", 1);
    put_nums(&o, f->F_ext[j], 6, 1.0);
  }
  puts_(&o, "]},\"solver\":{");
  const SimStats *st = &f->stats;
  putf(&o, "\"steps\":%ld,\"residual_evals\":%ld,\"jacobian_evals\":%ld,\"error_test_fails\":%ld,"
           "\"nonlin_conv_fails\":%ld,\"reinits\":%ld,\"last_step\":",
       st->steps, st->residual_evals, st->jacobian_evals, st->error_test_fails, st->nonlin_conv_fails, st->reinits);
  put_num(&o, st->last_step);
  puts_(&o, ",\"wall_s\":");
  put_num(&o, st->wall_s);
  puts_(&o, ",\"push_time\":");
  put_num(&o, st->push_time);
  puts_(&o, ",\"saturated_time\":");
  put_num(&o, st->saturated_time);
  puts_(&o, ",\"infeasible_time\":");
  put_num(&o, st->infeasible_time);
  puts_(&o, ",\"quat_drift\":");
  put_num(&o, f->quat_drift);
  puts_(&o, "},\"skipped\":0}");
  return finish(&o);
}
