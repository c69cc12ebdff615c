/* A room's life and what it tells: creation on a definition (canonical when recorded), the
 * state frames encoded once per field set and tick, hello, the run state, destruction. */
#include <assert.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "codec/codec.h"
#include "codec/command_record.h"
#include "room/room_internal.h"

double room_mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double room_wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *room_clock_name(RoomClock c) { return c == ROOM_LOCKSTEP ? "lockstep" : "realtime"; }

/* the room around an engine still to be made; NULL with err */
static Room *room_new(const RoomConfig *cfg, const RoomHost *host, char *err, size_t errlen) {
  Room *r = calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, errlen, "out of memory");
    return NULL;
  }
  r->cfg = *cfg;
  if (!r->cfg.name[0]) snprintf(r->cfg.name, sizeof r->cfg.name, "%s", cfg->id);
  r->cfg.record_path = NULL;     /* borrowed only until here */
  r->host = *host;
  r->st = cfg->stats ? cfg->stats : &r->own_stats;
  r->time_scale = cfg->clock == ROOM_LOCKSTEP ? 1.0 : cfg->time_scale;
  r->tick_hz = cfg->rate_hz;
  r->queue = calloc(ROOM_QUEUE, sizeof *r->queue);
  r->scratch = malloc(FRAME_MSG_MAX);
  if (!r->queue || !r->scratch) {
    snprintf(err, errlen, "out of memory");
    room_destroy(r);
    return NULL;
  }
  return r;
}

static void room_begin(Room *r, double now) {
  r->lim = codec_command_limits(r->eng.ops->force_limit(r->eng.sim));
  room_start_clock(r, now);
  r->idle_since = now;
}

/* The two forms a scenario comes in (short and body-named): how each is recorded, run and freed */
typedef int (*RowFn)(void *user, const SpatialFrame *f);
typedef struct ScenarioForm {
  size_t size;
  int spatial;                        /* codec_record_scenario's form */
  int (*engine)(Engine *e, const void *def, RowFn row, void *user, char *err, size_t errlen);
  void (*release)(void *canon);
} ScenarioForm;

static int short_engine(Engine *e, const void *d, RowFn row, void *u, char *err, size_t n) {
  return engine_short(e, d, row, u, err, n);
}
static void short_release(void *c) { codec_scenario_free(c); }
static int body_engine(Engine *e, const void *d, RowFn row, void *u, char *err, size_t n) {
  return engine_spatial(e, d, row, u, err, n);
}
static void body_release(void *c) { codec_spatial_scenario_free(c); }
static const ScenarioForm short_form = {sizeof(SimDef), 0, short_engine, short_release};
static const ScenarioForm body_form = {sizeof(SpatialDef), 1, body_engine, body_release};

static Room *room_create_form(const RoomConfig *cfg, const ScenarioForm *form, const void *def, const RoomHost *host,
                              double now, char *err, size_t errlen) {
  void *canon = NULL;
  char *line = NULL;
  Room *r = room_new(cfg, host, err, errlen);
  if (!r) return NULL;
  if (cfg->record_path) {
    /* the recording starts with the scenario as a replay will read it back: run exactly that */
    char msg[512];
    canon = malloc(form->size);
    line = canon ? codec_record_scenario(def, form->spatial, canon, msg, sizeof msg) : NULL;
    if (!line) {
      snprintf(err, errlen, "--record: %s", canon ? msg : "out of memory");
      free(canon);
      canon = NULL;
    }
  }
  int ok = (!cfg->record_path || line) &&
           form->engine(&r->eng, canon ? canon : def, cfg->scsv_row, cfg->scsv_user, err, errlen) == 0 &&
           (!cfg->record_path || room_record_open(r, cfg->record_path, line, err, errlen) == 0);
  if (canon) {
    form->release(canon);
    free(canon);
  }
  free(line);
  if (!ok) {
    room_destroy(r);
    return NULL;
  }
  room_begin(r, now);
  return r;
}

Room *room_create(const RoomConfig *cfg, const SimDef *def, const RoomHost *host, double now,
                  char *err, size_t errlen) {
  return room_create_form(cfg, &short_form, def, host, now, err, errlen);
}

Room *room_create_spatial(const RoomConfig *cfg, const SpatialDef *def, const RoomHost *host, double now,
                          char *err, size_t errlen) {
  return room_create_form(cfg, &body_form, def, host, now, err, errlen);
}

void room_destroy(Room *r) {
  if (!r) return;
  if (r->eng.sim) room_record_close(r, eng_t(r));
  else if (r->rec) fclose(r->rec);
  if (r->eng.sim) r->eng.ops->destroy(r->eng.sim);
  for (int i = 0; i < ROOM_CACHE; i++) free(r->cache[i]);
  free(r->scratch);
  free(r->queue);
  free(r);
}

const RoomFrame *room_frame(Room *r, unsigned fields) {
  assert(fields < ROOM_CACHE);
  RoomFrame *slot = r->cache[fields];
  if (!slot) slot = r->cache[fields] = calloc(1, sizeof *slot);
  if (!slot) slot = &r->cache_spare;
  else if (slot->seq == r->meta.seq) return slot;
  slot->fields = fields;
  slot->seq = r->meta.seq;
  slot->len = r->eng.ops->encode_head(r->eng.sim, slot->buf, sizeof slot->buf, &r->meta, fields);
  r->st->frames_encoded++;
  if (slot->len < 0) fprintf(stderr, "mmsim: state frame does not fit %zu bytes\n", sizeof slot->buf);
  return slot;
}

uint64_t room_seq(const Room *r) { return r->meta.seq; }

/* what the room is doing, in one word (hello, GET /rooms) */
static const char *run_state(const Room *r) {
  if (eng_failed(r)) return "failed";
  if (r->cfg.clock == ROOM_LOCKSTEP) return r->ended ? "ended" : r->job.active ? "stepping" : "ready";
  if (r->paused) return r->pause_cause == ROOM_PAUSE_END ? "ended" : "paused";
  return "running";
}

static const char *pause_reason(const Room *r) {
  if (!r->paused) return NULL;
  return r->pause_cause == ROOM_PAUSE_FAILURE ? "solver_failed"
         : r->pause_cause == ROOM_PAUSE_END   ? "end_of_run"
                                              : "command";
}

int room_hello(Room *r, char *buf, size_t cap, const char *server, int client_id) {
  int failed = eng_failed(r);
  HelloInfo h = {NULL, &r->lim, server, client_id, eng_t(r), r->paused, failed,
                 r->time_scale, r->cfg.rate_hz,
                 r->cfg.id, r->cfg.name, room_clock_name(r->cfg.clock), run_state(r),
                 pause_reason(r), failed ? eng_error(r) : NULL, r->lap, NULL, NULL, NULL};
  r->eng.ops->hello(r->eng.sim, &h);
  return codec_encode_hello(buf, cap, &h);
}

char *room_scenario_reply(const Room *r, const char *id_json, char *err, size_t errlen) {
  return r->eng.ops->scenario_reply(r->eng.sim, r->cfg.id, id_json, err, errlen);
}

void room_clients_changed(Room *r, int clients, double now) {
  if (clients == 0 && r->clients > 0) r->idle_since = now;
  r->clients = clients;
}

double room_idle_s(const Room *r, double now) { return r->clients > 0 ? 0.0 : now - r->idle_since; }

RoomSummary room_info(const Room *r) {
  int failed = eng_failed(r);
  RoomSummary i = {r->cfg.id, r->cfg.name, room_clock_name(r->cfg.clock), run_state(r),
                   failed ? eng_error(r) : "", eng_t(r), r->clients, failed, r->lap,
                   r->eng.ops->spatial ? "spatial" : "planar"};
  return i;
}

const char *room_id(const Room *r) { return r->cfg.id; }
RoomClock room_clock(const Room *r) { return r->cfg.clock; }
double room_t(const Room *r) { return eng_t(r); }
int room_failed(const Room *r) { return eng_failed(r); }
const CommandLimits *room_limits(const Room *r) { return &r->lim; }
double room_time_scale(const Room *r) { return r->time_scale; }
int room_paused(const Room *r) { return r->paused; }
double room_rtf(const Room *r) { return r->rtf; }

int room_recording(const Room *r) {
  if (!r->rec_path[0] && !r->cfg.scsv_row) return 0;
  return r->rec_failed || r->sampler.failed ? -1 : 1;
}

void room_set_tick_hz(Room *r, double hz) { r->tick_hz = hz; }
