/* JSON writers for the server messages of mmsim.v1: snprintf into the caller's buffer, one
 * pass, no allocation (state frames are written tens of times a second). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "codec/frame.h"
#include "codec/frame_out.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

static const char *const event_names[EV_COUNT] = {
  "disturbance_added", "disturbance_started", "disturbance_ended", "disturbances_cleared",
  "gains_changed", "paused", "resumed", "reset", "stepped", "time_scale_changed",
  "trajectory_changed", "resolver_changed", "solver_error", "end_of_run", "step_progress",
  "room_closing", "controller_changed"};

const char *codec_event_name(EventKind k) { return (k >= 0 && k < EV_COUNT) ? event_names[k] : NULL; }

/* ---- pieces ----------------------------------------------------------------------------- */

/* "x<sfx>":..,"y<sfx>":..,"<ang><sfx>_deg":.. from X[3] (m, m, rad; or their rates) */
static void put_pose_fields(Out *o, const double X[3], const char *ang, const char *sfx) {
  putf(o, "\"x%s\":", sfx);
  put_num(o, X[0]);
  putf(o, ",\"y%s\":", sfx);
  put_num(o, X[1]);
  putf(o, ",\"%s%s_deg\":", ang, sfx);
  put_num(o, X[2] * RAD2DEG);
}

/* {"x":..,"y":..,"<ang>_deg":..} */
static void put_pose(Out *o, const double X[3], const char *ang) {
  put(o, "{", 1);
  put_pose_fields(o, X, ang, "");
  put(o, "}", 1);
}

static void put_waypoints(Out *o, const Trajectory *tr) {
  put(o, "[", 1);
  for (int i = 0; i < tr->n; i++) {
    if (i) put(o, ",", 1);
    puts_(o, "{\"t\":");
    put_num(o, tr->w[i].t);
    puts_(o, ",\"macro\":");
    put_pose(o, tr->w[i].X, "phi");
    puts_(o, ",\"micro\":");
    put_pose(o, tr->w[i].x, "psi");
    put(o, "}", 1);
  }
  put(o, "]", 1);
}

/* ---- state ------------------------------------------------------------------------------ */

int codec_encode_state_tail(char *buf, size_t cap, uint64_t skipped, const char *id_json) {
  Out o = out_init(buf, cap);
  putf(&o, ",\"skipped\":%llu", (unsigned long long)skipped);
  if (id_json) {
    puts_(&o, ",\"id\":");
    puts_(&o, id_json);
  }
  put(&o, "}", 1);
  return finish(&o);
}

/* ---- hello ------------------------------------------------------------------------------ */

static void put_params(Out *o, const ModelParams *p) {
  putf(o, "{\"R_A\":%.15g,\"R_B\":%.15g,\"R_a\":%.15g,\"R_b\":%.15g", p->R_A, p->R_B, p->R_a, p->R_b);
  const char *names[4] = {"theta_A_deg", "theta_B_deg", "theta_a_deg", "theta_b_deg"};
  const double *th[4] = {p->theta_A, p->theta_B, p->theta_a, p->theta_b};
  for (int k = 0; k < 4; k++) {
    putf(o, ",\"%s\":[", names[k]);
    for (int i = 0; i < MODEL_NC; i++) {
      /* 12 digits give -135 back for -135 deg stored in radians */
      putf(o, "%s%.12g", i ? "," : "", th[k][i] * RAD2DEG);
    }
    put(o, "]", 1);
  }
  putf(o, ",\"M\":%.15g,\"I_M\":%.15g,\"rho_M\":%.15g,\"m\":%.15g,\"I_m\":%.15g,\"rho_m\":%.15g,"
          "\"tau_A_max\":%.15g,\"tau_a_max\":%.15g}",
       p->M, p->I_M, p->rho_M, p->m, p->I_m, p->rho_m, p->tau_A_max, p->tau_a_max);
}

/* the robot as its file describes it (docs/robot.md, no description); NULL: the paper's robot
 * from the planar parameters */
/* from "rates" to the run state, without the closing brace (the spatial hello shares it) */
void codec_put_hello_tail(Out *o, const HelloInfo *h) {
  const CommandLimits *l = h->lim;
  putf(o, ",\"rates\":{\"default_hz\":%.9g,\"min_hz\":%.9g,\"max_hz\":%.9g},\"state_fields\":[",
       h->default_rate_hz, l->rate_min_hz, l->rate_max_hz);
  for (int b = 0; b < FRAME_F_COUNT; b++) putf(o, "%s\"%s\"", b ? "," : "", codec_field_name(b));
  puts_(o, "]");
  if (h->room_id) {
    puts_(o, ",\"room\":{\"id\":");
    put_str(o, h->room_id);
    puts_(o, ",\"name\":");
    put_str(o, h->room_name ? h->room_name : h->room_id);
    puts_(o, ",\"clock\":");
    put_str(o, h->clock ? h->clock : "realtime");
    puts_(o, "}");
  }
  if (h->run_state) {
    puts_(o, ",\"run_state\":");
    put_str(o, h->run_state);
    puts_(o, ",\"pause_reason\":");
    if (h->pause_reason) put_str(o, h->pause_reason);
    else puts_(o, "null");
    puts_(o, ",\"failure\":");
    if (h->failure && h->failure[0]) put_str(o, h->failure);
    else puts_(o, "null");
    putf(o, ",\"lap\":%d", h->lap);
  }
}

int codec_encode_hello(char *buf, size_t cap, const HelloInfo *h) {
  if (h->spatial) return codec_encode_spatial_hello(buf, cap, h);
  const SimDef *d = h->def;
  const CommandLimits *l = h->lim;
  Out o = out_init(buf, cap);
  puts_(&o, "{\"type\":\"hello\",\"protocol\":\"" CMD_PROTOCOL "\",\"server\":");
  put_str(&o, h->server);
  putf(&o, ",\"client_id\":%d,\"t\":%.9g,\"paused\":%s,\"failed\":%s,\"time_scale\":%.9g,"
           "\"resolver\":\"%s\",\"params\":",
       h->client_id, h->t, h->paused ? "true" : "false", h->failed ? "true" : "false",
       h->time_scale, codec_resolver_name(d->resolver) ? codec_resolver_name(d->resolver) : "pinv");
  put_params(&o, &d->params);
  puts_(&o, ",\"robot\":");
  codec_put_robot(&o, h->robot, &d->params);
  puts_(&o, ",\"scenario\":{\"name\":");
  put_str(&o, d->name);
  putf(&o, ",\"duration\":%.9g,\"end_mode\":\"%s\",\"waypoints\":", d->duration,
       d->end_mode == SIM_END_HOLD ? "hold" : "restart");
  put_waypoints(&o, &d->traj);
  puts_(&o, ",\"disturbances\":[");
  for (int i = 0; i < d->n_dist && i < SIM_MAX_DIST; i++) {
    const Disturbance *x = &d->dist[i];
    const char *kind = codec_dist_kind_name(x->kind);
    putf(&o, "%s{\"target\":\"%s\",\"kind\":\"%s\",\"start\":%.9g,\"duration\":%.9g}", i ? "," : "",
         x->target == DIST_MICRO ? "micro" : "macro", kind ? kind : "step", x->start,
         x->duration > 0.0 ? x->duration : 0.0);
  }
  puts_(&o, "]},\"gains\":{\"macro\":");
  put_kpkd(&o, d->gains[SIM_MACRO].kp, d->gains[SIM_MACRO].kd, 3);
  puts_(&o, ",\"micro\":");
  put_kpkd(&o, d->gains[SIM_MICRO].kp, d->gains[SIM_MICRO].kd, 3);
  putf(&o, "},\"limits\":{\"max_message_bytes\":%d,\"gain_max\":%.9g,\"force_limit\":%.9g,"
           "\"time_scale_max\":%.9g,\"step_n_max\":%ld,\"step_dt_max\":%.9g,\"max_waypoints\":%d,"
           "\"max_disturbances\":%d,\"gust_max_components\":%d,\"tau_max\":[%.9g,%.9g],"
           "\"tau_min\":[%.9g,%.9g]}",
       CMD_MAX_BYTES, l->gain_max, l->force_limit, l->time_scale_max, l->step_n_max,
       l->step_dt_max, TRAJ_MAX_WAYPOINTS, SIM_MAX_DIST, GUST_MAX_COMPONENTS,
       d->params.tau_A_max, d->params.tau_a_max, d->tau_min[0], d->tau_min[1]);
  codec_put_hello_tail(&o, h);
  puts_(&o, "}");
  return finish(&o);
}

/* ---- event ------------------------------------------------------------------------------ */

static void put_dist_spec(Out *o, const DistSpec *d, double start) {
  const char *kind = codec_dist_kind_name(d->kind);
  putf(o, "{\"target\":\"%s\",\"kind\":\"%s\",\"start\":", codec_stage_name(d->target),
       kind ? kind : "step");
  put_num(o, start);
  puts_(o, ",\"duration\":");
  put_num(o, d->duration);
  if (d->kind == DIST_WIND && d->shear_z_ref > 0) {
    puts_(o, ",\"shear\":{\"z_ref\":");
    put_num(o, d->shear_z_ref);
    puts_(o, ",\"alpha\":");
    put_num(o, d->shear_alpha);
    puts_(o, "}");
  }
  if (d->kind == DIST_GUST || d->kind == DIST_WIND) {
    puts_(o, d->kind == DIST_WIND ? ",\"velocity\":" : ",\"mean\":");
    put_nums(o, d->mean, 3, 1.0);
    puts_(o, ",\"sigma\":");
    put_nums(o, d->sigma, 3, 1.0);
    puts_(o, ",\"f_c_hz\":");
    put_num(o, d->f_c_hz);
    puts_(o, ",\"f_min_hz\":");
    put_num(o, d->f_min_hz);
    puts_(o, ",\"f_max_hz\":");
    put_num(o, d->f_max_hz);
    putf(o, ",\"n\":%d,\"seed\":%llu", d->n, (unsigned long long)d->seed);
  } else {
    puts_(o, ",\"F\":");
    put_nums(o, d->F, 3, 1.0);
    if (d->kind == DIST_SINE) {
      puts_(o, ",\"freq_hz\":");
      put_num(o, d->freq_hz);
      puts_(o, ",\"phase_deg\":");
      put_num(o, d->phase_deg);
    }
  }
  put(o, "}", 1);
}

int codec_encode_event(char *buf, size_t cap, const Event *e) {
  Out o = out_init(buf, cap);
  const char *name = codec_event_name(e->kind);
  if (!name) return -1;
  putf(&o, "{\"type\":\"event\",\"event\":\"%s\",\"t\":", name);
  put_num(&o, e->t);
  putf(&o, ",\"source\":%d", e->source > 0 ? e->source : 0);
  switch (e->kind) {
    case EV_DISTURBANCE_ADDED:
      puts_(&o, ",\"disturbance\":");
      put_dist_spec(&o, e->dist, e->dist_start);
      break;
    case EV_DISTURBANCE_STARTED:
    case EV_DISTURBANCE_ENDED: {
      const char *kind = codec_dist_kind_name(e->dist_kind);
      putf(&o, ",\"index\":%d,\"target\":", e->index);
      put_str(&o, e->target == DIST_MACRO ? "macro" : e->target == DIST_MICRO || !e->target_name ? "micro" : e->target_name);
      putf(&o, ",\"kind\":\"%s\"", kind ? kind : "step");
      break;
    }
    case EV_GAINS_CHANGED:
      if (e->sgains) {
        codec_put_spatial_gains_event(&o, e);
        break;
      }
      putf(&o, ",\"stage\":\"%s\",\"kp\":", e->stage == SIM_MICRO ? "micro" : "macro");
      put_nums(&o, e->gains->kp, 3, 1.0);
      puts_(&o, ",\"kd\":");
      put_nums(&o, e->gains->kd, 3, 1.0);
      break;
    case EV_PAUSED:
    case EV_RESUMED:
    case EV_RESET:
      puts_(&o, ",\"reason\":");
      put_str(&o, e->reason ? e->reason : "command");
      break;
    case EV_STEPPED:
      puts_(&o, ",\"dt\":");
      put_num(&o, e->dt);
      break;
    case EV_TIME_SCALE_CHANGED:
      puts_(&o, ",\"time_scale\":");
      put_num(&o, e->time_scale);
      break;
    case EV_TRAJECTORY_CHANGED:
      puts_(&o, ",\"waypoints\":");
      if (e->move) codec_put_body_waypoints(&o, e->move, e->robot);
      else put_waypoints(&o, e->traj);
      break;
    case EV_RESOLVER_CHANGED:
      putf(&o, ",\"resolver\":\"%s\"", codec_resolver_name(e->resolver) ? codec_resolver_name(e->resolver) : "pinv");
      break;
    case EV_CONTROLLER_CHANGED:   /* the command's object, printed by cJSON when it was parsed */
      puts_(&o, ",\"controller\":");
      puts_(&o, e->controller ? e->controller : "null");
      break;
    case EV_SOLVER_ERROR:
      puts_(&o, ",\"message\":");
      put_str(&o, e->message);
      break;
    case EV_END_OF_RUN:
      puts_(&o, ",\"behaviour\":");
      put_str(&o, e->reason ? e->reason : "hold");
      putf(&o, ",\"lap\":%d", e->lap);
      break;
    case EV_STEP_PROGRESS:
      puts_(&o, ",\"target\":");
      put_num(&o, e->step_target);
      break;
    case EV_ROOM_CLOSING:
      puts_(&o, ",\"room\":");
      put_str(&o, e->room ? e->room : "");
      puts_(&o, ",\"reason\":");
      put_str(&o, e->reason ? e->reason : "closed");
      break;
    default:
      break;
  }
  put(&o, "}", 1);
  return finish(&o);
}

/* ---- replies ---------------------------------------------------------------------------- */

int codec_encode_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t,
                     double wall_time) {
  Out o = out_init(buf, cap);
  const char *name = codec_command_name(type);
  if (!name) return -1;
  puts_(&o, "{\"type\":\"ack\"");
  if (id_json) {
    puts_(&o, ",\"id\":");
    puts_(&o, id_json);
  }
  putf(&o, ",\"command\":\"%s\",\"t\":", name);
  put_num(&o, t);
  if (wall_time >= 0.0) putf(&o, ",\"wall_time\":%.6f", wall_time);
  put(&o, "}", 1);
  return finish(&o);
}

int codec_encode_error(char *buf, size_t cap, CommandErrorCode code, const char *field,
                       const char *message, const char *id_json) {
  Out o = out_init(buf, cap);
  const char *name = codec_error_name(code);
  putf(&o, "{\"type\":\"error\",\"code\":\"%s\"", name && code != CERR_NONE ? name : "internal");
  if (field && field[0]) {
    puts_(&o, ",\"field\":");
    put_str(&o, field);
  }
  puts_(&o, ",\"message\":");
  put_str(&o, message ? message : "");
  if (id_json) {
    puts_(&o, ",\"id\":");
    puts_(&o, id_json);
  }
  put(&o, "}", 1);
  return finish(&o);
}
