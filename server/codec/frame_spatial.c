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
    puts_(o, i ? ",{\"name\":" : "{\"name\":");
    put_str(o, c->name);
    puts_(o, ",\"anchor\":");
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
    if (c->model == ROBOT_CABLE_CATENARY) {
      puts_(o, ",\"model\":\"catenary\",\"EA\":");
      put_num(o, c->EA);
    }
    if (c->model == ROBOT_CABLE_LUMPED) {
      puts_(o, ",\"model\":\"lumped\",\"EA\":");
      put_num(o, c->EA);
      putf(o, ",\"segments\":%d,\"damping_ratio\":", c->segments);
      put_num(o, c->damping_ratio);
    }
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

/* the angle about z of a unit quaternion [w, x, y, z] of a rotation about z (rad) */
static double yaw(const double q[4]) { return 2.0 * atan2(q[3], q[0]); }

/* "<key>":{"x":..,"y":..,"<ang>_deg":..[,"xd":..,"yd":..,"<ang>d_deg":..]} of body j, from p and
 * the angle of q about z, with v and w about z when v is not NULL (the short form's poses) */
static void put_plane_pose(Out *o, const char *key, const double p[3], double angle, const double *v, double w,
                           const char *ang) {
  putf(o, "\"%s\":{\"x\":", key);
  put_num(o, p[0]);
  puts_(o, ",\"y\":");
  put_num(o, p[1]);
  putf(o, ",\"%s_deg\":", ang);
  put_num(o, angle * RAD2DEG);
  if (v) {
    puts_(o, ",\"xd\":");
    put_num(o, v[0]);
    puts_(o, ",\"yd\":");
    put_num(o, v[1]);
    putf(o, ",\"%sd_deg\":", ang);
    put_num(o, w * RAD2DEG);
  }
  put(o, "}", 1);
}

/* the short form's groups macro, micro, desired, error (bodies 0 and 1 in the plane) */
static void put_short_poses(Out *o, const SpatialFrame *f, unsigned fields) {
  static const char *const stage[2] = {"macro", "micro"}, *const ang[2] = {"phi", "psi"};
  for (int j = 0; j < 2; j++)
    if (fields & (j ? FRAME_F_MICRO : FRAME_F_MACRO)) {
      put(o, ",", 1);
      put_plane_pose(o, stage[j], f->p[j], yaw(f->q[j]), f->v[j], f->w[j][2], ang[j]);
    }
  for (int g = 0; g < 2; g++) {
    if (!(fields & (g ? FRAME_F_ERROR : FRAME_F_DESIRED))) continue;
    puts_(o, g ? ",\"error\":{" : ",\"desired\":{");
    for (int j = 0; j < 2; j++) {
      if (j) put(o, ",", 1);
      if (g) put_plane_pose(o, stage[j], f->err_pos[j], f->err_rot[j][2], NULL, 0, ang[j]);
      else put_plane_pose(o, stage[j], f->p_des[j], yaw(f->q_des[j]), NULL, 0, ang[j]);
    }
    put(o, "}", 1);
  }
}

/* the head of a spatial state frame; short_view: with the short form's planar groups too */
static int state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                      unsigned fields, int short_view) {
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
  if (short_view) put_short_poses(&o, f, fields);
  if (fields & (FRAME_F_MACRO | FRAME_F_MICRO | FRAME_F_DESIRED | FRAME_F_ERROR)) {
    puts_(&o, ",\"bodies\":[");
    for (int j = 0; j < r->n_bodies; j++) {
      if (j) put(&o, ",", 1);
      put_body(&o, r, f, j);
    }
    put(&o, "]", 1);
  }
  if (fields & FRAME_F_CABLES) {
    /* the short form's cables have no names in the frame (hello.robot has them): clients that
     * index its arrays by position (mmsim_client's columns cables.tension[3]) keep their columns */
    puts_(&o, ",\"cables\":{");
    if (!short_view) {
      puts_(&o, "\"name\":[");
      for (int i = 0; i < nc; i++) {
        if (i) put(&o, ",", 1);
        put_str(&o, r->cable[i].name);
      }
      puts_(&o, "],");
    }
    puts_(&o, "\"A\":[");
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
    if (short_view) {   /* each cable's direction from A to B in the plane (the paper's alpha_i, beta_i) */
      puts_(&o, ",\"angle_deg\":[");
      for (int i = 0; i < nc; i++) {
        if (i) put(&o, ",", 1);
        put_num(&o, RAD2DEG * atan2(f->B[i][1] - f->A[i][1], f->B[i][0] - f->A[i][0]));
      }
      put(&o, "]", 1);
    }
    puts_(&o, ",\"tension\":");
    put_nums(&o, f->tau, nc, 1.0);
    puts_(&o, ",\"tension_cmd\":");
    put_nums(&o, f->tau_cmd, nc, 1.0);
    puts_(&o, ",\"saturated\":");
    put_bools(&o, f->saturated, nc);
    puts_(&o, ",\"push\":");
    put_bools(&o, f->push, nc);
    putf(&o, ",\"infeasible\":%s", f->infeasible ? "true" : "false");
    codec_put_catenary_frame(&o, r, f);
    put(&o, "}", 1);
  }
  if (fields & FRAME_F_DISTURBANCE) {
    puts_(&o, ",\"disturbance\":{");
    if (short_view) {   /* [fx, fy, mz] on bodies 0 and 1 */
      for (int j = 0; j < 2; j++) {
        double F[3] = {f->F_ext[j][0], f->F_ext[j][1], f->F_ext[j][5]};
        puts_(&o, j ? ",\"F_d\":" : "\"F_D\":");
        put_nums(&o, F, 3, 1.0);
      }
      put(&o, ",", 1);
    }
    puts_(&o, "\"F_ext\":[");
    for (int j = 0; j < r->n_bodies; j++) {
      if (j) put(&o, ",", 1);
      put_nums(&o, f->F_ext[j], 6, 1.0);
    }
    puts_(&o, "]}");
  }
  if (fields & FRAME_F_SOLVER) {
    const SimStats *st = &f->stats;
    putf(&o, ",\"solver\":{\"steps\":%ld,\"residual_evals\":%ld,\"jacobian_evals\":%ld,\"error_test_fails\":%ld,"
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
    put(&o, "}", 1);
  }
  return finish(&o);
}

int codec_encode_spatial_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                    unsigned fields) {
  return state_head(buf, cap, r, f, m, fields, 0);
}

int codec_encode_short_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                  unsigned fields) {
  return state_head(buf, cap, r, f, m, fields, 1);
}

int codec_encode_spatial_state(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m) {
  int len = codec_encode_spatial_state_head(buf, cap, r, f, m, FRAME_F_ALL);
  if (len < 0) return -1;
  int tail = snprintf(buf + len, cap - (size_t)len, ",\"skipped\":0}");
  return tail < 0 || (size_t)tail >= cap - (size_t)len ? -1 : len + tail;
}

/* ---- hello of a spatial room ---------------------------------------------------------------- */

/* bodies 0 and 1 are the stages macro and micro; others go by their body name */
static const char *stage_key(const Robot *r, int j) { return j == 0 ? "macro" : j == 1 ? "micro" : r->body[j].name; }

int codec_encode_spatial_hello(char *buf, size_t cap, const HelloInfo *h) {
  const SpatialDef *d = h->spatial;
  const Robot *r = &d->robot;
  const CommandLimits *l = h->lim;
  Out o = out_init(buf, cap);
  puts_(&o, "{\"type\":\"hello\",\"protocol\":\"" CMD_PROTOCOL "\",\"server\":");
  put_str(&o, h->server);
  putf(&o, ",\"client_id\":%d,\"t\":%.9g,\"paused\":%s,\"failed\":%s,\"time_scale\":%.9g,\"resolver\":\"%s\",\"robot\":",
       h->client_id, h->t, h->paused ? "true" : "false", h->failed ? "true" : "false", h->time_scale,
       d->resolver == SIM_RESOLVER_FEASIBLE ? "feasible" : "pinv");
  codec_put_robot(&o, r, NULL);
  puts_(&o, ",\"scenario\":{\"name\":");
  put_str(&o, d->name);
  putf(&o, ",\"duration\":%.9g,\"end_mode\":\"%s\",\"trajectory\":{\"duration\":%.9g,\"bodies\":{", d->duration,
       d->end_mode == SIM_END_HOLD ? "hold" : "restart", d->move.t[d->move.n - 1]);
  /* the first and the last waypoint (the scenario's one segment); the rest is in get_scenario */
  for (int j = 0, last = d->move.n - 1; j < r->n_bodies; j++) {
    if (j) put(&o, ",", 1);
    put_str(&o, r->body[j].name);
    puts_(&o, ":{\"from\":");
    put_nums(&o, d->move.p[0][j], 3, 1.0);
    puts_(&o, ",\"to\":");
    put_nums(&o, d->move.p[last][j], 3, 1.0);
    puts_(&o, ",\"rotation_deg\":");
    put_nums(&o, d->move.rot[last][j], 3, RAD2DEG);
    put(&o, "}", 1);
  }
  puts_(&o, "}},\"disturbances\":[");
  for (int i = 0; i < d->n_dist && i < SIM_MAX_DIST; i++) {
    const Disturbance *x = &d->dist[i];
    const char *kind = codec_dist_kind_name(x->kind);
    putf(&o, "%s{\"target\":", i ? "," : "");
    put_str(&o, stage_key(r, x->target));
    putf(&o, ",\"kind\":\"%s\",\"start\":%.9g,\"duration\":%.9g}", kind ? kind : "step", x->start,
         x->duration > 0.0 ? x->duration : 0.0);
  }
  puts_(&o, "]},\"gains\":{");
  for (int j = 0; j < r->n_bodies; j++) {
    if (j) put(&o, ",", 1);
    put_str(&o, stage_key(r, j));
    put(&o, ":", 1);
    put_kpkd(&o, d->gains[j].kp, d->gains[j].kd, 6);
  }
  putf(&o, "},\"limits\":{\"max_message_bytes\":%d,\"gain_max\":%.9g,\"force_limit\":%.9g,"
           "\"time_scale_max\":%.9g,\"step_n_max\":%ld,\"step_dt_max\":%.9g,\"max_waypoints\":%d,"
           "\"max_disturbances\":%d,\"gust_max_components\":%d,\"tau_max\":[",
       CMD_MAX_BYTES, l->gain_max, l->force_limit, l->time_scale_max, l->step_n_max, l->step_dt_max, SSIM_MAX_WAYPOINTS, SIM_MAX_DIST,
       GUST_MAX_COMPONENTS);
  /* per body: the largest tension limit of its cables, and the feasible resolver's floor */
  for (int j = 0; j < r->n_bodies; j++) {
    double hi = 0;
    for (int i = 0; i < r->n_cables; i++)
      if (r->cable[i].body == j && r->cable[i].tau_max > hi) hi = r->cable[i].tau_max;
    putf(&o, j ? ",%.9g" : "%.9g", hi);
  }
  puts_(&o, "],\"tau_min\":");
  put_nums(&o, d->tau_pre, r->n_bodies, 1.0);
  put(&o, "}", 1);
  codec_put_hello_tail(&o, h);
  puts_(&o, "}");
  return finish(&o);
}

/* gains_changed of a spatial room: the stage (bodies 0 and 1 only), the body, and kp, kd of 6 */
void codec_put_spatial_gains_event(Out *o, const Event *e) {
  if (e->stage == 0 || e->stage == 1) putf(o, ",\"stage\":\"%s\"", e->stage ? "micro" : "macro");
  puts_(o, ",\"body\":");
  put_str(o, e->body);
  puts_(o, ",\"kp\":");
  put_nums(o, e->sgains->kp, 6, 1.0);
  puts_(o, ",\"kd\":");
  put_nums(o, e->sgains->kd, 6, 1.0);
}

void codec_put_body_waypoints(Out *o, const SpatialMove *mv, const Robot *r) {
  put(o, "[", 1);
  for (int i = 0; i < mv->n; i++) {
    puts_(o, i ? ",{\"t\":" : "{\"t\":");
    put_num(o, mv->t[i]);
    puts_(o, ",\"bodies\":{");
    for (int j = 0; j < r->n_bodies; j++) {
      if (j) put(o, ",", 1);
      put_str(o, r->body[j].name);
      puts_(o, ":{\"p\":");
      put_nums(o, mv->p[i][j], r->dim, 1.0);
      puts_(o, ",\"rotation_deg\":");
      if (r->dim == 2) put_num(o, mv->rot[i][j][2] * RAD2DEG);
      else put_nums(o, mv->rot[i][j], 3, RAD2DEG);
      put(o, "}", 1);
    }
    puts_(o, "}}");
  }
  put(o, "]", 1);
}
