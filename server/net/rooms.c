/* The rooms a server hosts: main at the start, create_room / join_room / leave_room /
 * list_rooms / close_room from clients, the idle timeout, GET /rooms. A room is closed whole:
 * its clients hear room_closing and go back to main. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "codec/codec.h"
#include "net/net_internal.h"

/* where room id records: "" = none; -1 if the path does not fit */
static int record_path_for(const NetServer *n, const char *id, char *path, size_t cap) {
  path[0] = '\0';
  if (n->record_dir[0]) {
    int len = snprintf(path, cap, "%s/%s.jsonl", n->record_dir, id);
    if (len < 0 || (size_t)len >= cap) return -1;
  } else if (strcmp(id, "main") == 0 && n->cfg.record_path) {
    snprintf(path, cap, "%s", n->cfg.record_path);
  }
  return 0;
}

/* a room on def, or on sdef when that is not NULL (a spatial scenario) */
static Room *make_room(NetServer *n, const char *id, const char *name, RoomClock clock, int no_end,
                       const SimDef *def, const SpatialDef *sdef, char *err, size_t errlen) {
  char path[PATH_MAX + 64];
  RoomConfig rc;
  memset(&rc, 0, sizeof rc);
  snprintf(rc.id, sizeof rc.id, "%s", id);
  snprintf(rc.name, sizeof rc.name, "%s", name ? name : "");
  rc.clock = clock;
  rc.no_end = no_end;
  rc.rate_hz = n->cfg.rate_hz;
  rc.time_scale = n->cfg.time_scale;
  rc.stats = &n->stats.room;
  if (record_path_for(n, id, path, sizeof path) != 0) {
    snprintf(err, errlen, "--record: the path of room %s is too long", id);
    return NULL;
  }
  rc.record_path = path[0] ? path : NULL;
  if (strcmp(id, "main") == 0) {
    rc.scsv_row = n->cfg.scsv_row;
    rc.scsv_user = n->cfg.scsv_user;
  }
  if (sdef) return room_create_spatial(&rc, sdef, &n->host, room_mono(), err, errlen);
  return room_create(&rc, def, &n->host, room_mono(), err, errlen);
}

int net_rooms_start(NetServer *n, const SimDef *def, char *err, size_t errlen) {
  struct stat st;
  const char *rec = n->cfg.record_path;
  if (rec && stat(rec, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (strlen(rec) >= sizeof n->record_dir) {
      snprintf(err, errlen, "--record: '%s' is too long", rec);
      return -1;
    }
    snprintf(n->record_dir, sizeof n->record_dir, "%s", rec);
  }
  Room *main = make_room(n, "main", "main", ROOM_REALTIME, 0, def, n->cfg.spatial, err, errlen);
  if (!main) return -1;
  n->rooms[0] = main;
  n->n_rooms = 1;
  return 0;
}

Room *net_room_find(const NetServer *n, const char *id) {
  for (int i = 0; i < n->n_rooms; i++)
    if (strcmp(room_id(n->rooms[i]), id) == 0) return n->rooms[i];
  return NULL;
}

int net_room_clients(const NetServer *n, const Room *r) {
  int k = 0;
  for (const NetSession *s = n->sessions; s; s = s->next) k += s->room == r;
  return k;
}

void net_session_join(NetServer *n, NetSession *s, Room *room) {
  Room *was = s->room;
  double now = room_mono();
  s->room = room;
  s->last_seq = 0;
  s->frame_due = room != NULL;      /* the room's state right after its hello */
  if (was && was != room) room_clients_changed(was, net_room_clients(n, was), now);
  if (!room) return;
  room_clients_changed(room, net_room_clients(n, room), now);
  if (!was) {
    s->hello_pending = 1;            /* the first message of a connection */
    lws_callback_on_writable(s->wsi);
    return;
  }
  /* a change of room: the new room's hello after what is already queued (the ack) */
  int len = room_hello(room, n->scratch, FRAME_MSG_MAX, n->server_name, s->id);
  if (len > 0) net_session_send(s, n->scratch, (size_t)len);
}

static void reply_room(NetServer *n, NetSession *s, const Command *c, Room *r) {
  RoomSummary info = room_info(r);
  n->stats.room.commands_accepted++;
  int len = codec_encode_room_ack(n->scratch, FRAME_MSG_MAX, c->type, c->has_id ? c->id : NULL,
                                  info.t, &info);
  if (len > 0) net_session_send(s, n->scratch, (size_t)len);
}

/* every client of the server hears it; those in r go back to main */
static void close_room(NetServer *n, int index, int source, const char *reason) {
  Room *r = n->rooms[index];
  Event e = {.kind = EV_ROOM_CLOSING, .t = room_t(r), .source = source,
             .room = room_id(r), .reason = reason};
  int len = codec_encode_event(n->scratch, FRAME_MSG_MAX, &e);
  if (len > 0) net_broadcast(n, n->scratch, (size_t)len);
  fprintf(stderr, "mmsim: room %s closed (%s)\n", room_id(r), reason);
  for (NetSession *s = n->sessions; s; s = s->next)
    if (s->room == r) net_session_join(n, s, n->rooms[0]);
  size_t after = (size_t)(n->n_rooms - index - 1);
  memmove(&n->rooms[index], &n->rooms[index + 1], sizeof n->rooms[0] * after);
  memmove(&n->creator[index], &n->creator[index + 1], sizeof n->creator[0] * after);
  memmove(&n->creator_gone[index], &n->creator_gone[index + 1], sizeof n->creator_gone[0] * after);
  n->n_rooms--;
  n->stats.rooms_closed++;
  room_destroy(r);
}

/* a scenario of the server's folder as a client names it: a regular file of at most a
 * message's size, its robot by a plain name in the robot folder (codec_served_robot) */
static int load_served(NetServer *n, const char *f, SimDef **def, SpatialDef **sdef, char *err, size_t errlen) {
  char path[PATH_MAX + CMD_FILE_MAX + 8];
  cJSON *doc;
  int rc = -1;
  codec_json_in_dir(path, sizeof path, n->scenario_dir, f);
  if (codec_read_json_file_max(path, f, CODEC_SERVED_MAX, &doc, err, errlen)) return -1;
  if (codec_served_robot(doc, n->robot_dir, err, errlen)) goto done;
  if (codec_scenario_doc_is_spatial(doc, n->scenario_dir)) {
    if (!(*sdef = malloc(sizeof **sdef))) goto oom;
    if (codec_spatial_scenario_from_json(doc, *sdef, n->scenario_dir, err, errlen) == 0) rc = 0;
    else free(*sdef), *sdef = NULL;
  } else {
    if (!(*def = malloc(sizeof **def))) goto oom;
    if (codec_scenario_from_json(doc, *def, n->scenario_dir, err, errlen) == 0) rc = 0;
    else free(*def), *def = NULL;
  }
  goto done;
oom:
  snprintf(err, errlen, "out of memory");
done:
  cJSON_Delete(doc);
  return rc;
}

/* create_room: the scenario inline or from the server's folder */
static void create(NetServer *n, NetSession *s, const Command *c) {
  const char *id = c->has_id ? c->id : NULL;
  char err[1024], rid[CMD_ROOM_ID_MAX];
  if (n->n_rooms - 1 >= n->cfg.max_rooms) {
    snprintf(err, sizeof err, "create_room: the server holds its %d rooms besides main (--max-rooms): "
             "close one first", n->cfg.max_rooms);
    net_send_error(s, CERR_LIMIT_REACHED, "", err, id);
    return;
  }
  SimDef *def = c->u.room.scenario, *loaded = NULL;
  SpatialDef *sdef = c->u.room.spatial;
  SpatialDef *sloaded = NULL;
  if (!def && !sdef) {
    const char *f = c->u.room.file;
    if (load_served(n, f, &loaded, &sloaded, err, sizeof err) != 0) {
      char msg[1200];
      snprintf(msg, sizeof msg, "scenario: '%s' in the server's scenario folder: %s", f, err);
      fprintf(stderr, "mmsim: client %d: %s\n", s->id, msg);
      net_send_error(s, strncmp(err, "robot:", 6) == 0 ? CERR_BAD_FIELD : CERR_NOT_FOUND,
                     strncmp(err, "robot:", 6) == 0 ? "robot" : "scenario", msg, id);
      return;
    }
    def = loaded;
    sdef = sloaded;
  }
  /* the request's duration and end replace the scenario's (duration 0: no end) */
  double duration = c->u.room.duration;
  if (duration > 0.0) *(sdef ? &sdef->duration : &def->duration) = duration;
  if (c->u.room.end >= 0) *(sdef ? &sdef->end_mode : &def->end_mode) = (SimEndMode)c->u.room.end;
  snprintf(rid, sizeof rid, "r%d", ++n->next_room);
  Room *r = make_room(n, rid, c->u.room.name[0] ? c->u.room.name : NULL,
                      c->u.room.lockstep ? ROOM_LOCKSTEP : ROOM_REALTIME, duration == 0.0, def, sdef,
                      err, sizeof err);
  if (loaded) {
    codec_scenario_free(loaded);
    free(loaded);
  }
  if (sloaded) {
    codec_spatial_scenario_free(sloaded);
    free(sloaded);
  }
  if (!r) {
    char msg[1100];
    snprintf(msg, sizeof msg, "scenario: %s", err);
    net_send_error(s, CERR_OUT_OF_RANGE, "scenario", msg, id);
    return;
  }
  n->creator[n->n_rooms] = s->id;
  n->creator_gone[n->n_rooms] = 0.0;
  n->rooms[n->n_rooms++] = r;
  n->stats.rooms_created++;
  reply_room(n, s, c, r);
}

static int find_index(const NetServer *n, const char *id) {
  for (int i = 0; i < n->n_rooms; i++)
    if (strcmp(room_id(n->rooms[i]), id) == 0) return i;
  return -1;
}

static void no_such_room(NetSession *s, const Command *c) {
  char msg[128];
  snprintf(msg, sizeof msg, "room: no room '%s' (list_rooms lists them)", c->u.room.room);
  net_send_error(s, CERR_NOT_FOUND, "room", msg, c->has_id ? c->id : NULL);
}

void net_room_request(NetServer *n, NetSession *s, const Command *c) {
  const char *id = c->has_id ? c->id : NULL;
  switch (c->type) {
    case CMD_CREATE_ROOM:
      create(n, s, c);
      return;
    case CMD_JOIN_ROOM: {
      Room *r = net_room_find(n, c->u.room.room);
      if (!r) {
        no_such_room(s, c);
        return;
      }
      reply_room(n, s, c, r);
      net_session_join(n, s, r);
      return;
    }
    case CMD_LEAVE_ROOM:
      reply_room(n, s, c, n->rooms[0]);
      net_session_join(n, s, n->rooms[0]);
      return;
    case CMD_LIST_ROOMS: {
      RoomSummary list[NET_ROOMS_MAX];
      for (int i = 0; i < n->n_rooms; i++) list[i] = room_info(n->rooms[i]);
      int len = codec_encode_rooms(n->scratch, FRAME_MSG_MAX, list, n->n_rooms, 1, id);
      if (len < 0) {
        net_send_error(s, CERR_INTERNAL, "", "the room list does not fit a message", id);
        return;
      }
      n->stats.room.commands_accepted++;
      net_session_send(s, n->scratch, (size_t)len);
      return;
    }
    case CMD_CLOSE_ROOM: {
      int i = find_index(n, c->u.room.room);
      if (i < 0) {
        no_such_room(s, c);
        return;
      }
      if (i == 0) {
        net_send_error(s, CERR_BAD_FIELD, "room", "room: main cannot be closed", id);
        return;
      }
      reply_room(n, s, c, n->rooms[i]);
      close_room(n, i, s->id, "closed");
      return;
    }
    default:
      return;
  }
}

void net_rooms_idle(NetServer *n, double now) {
  for (int i = n->n_rooms - 1; i >= 1; i--) {
    double idle = room_idle_s(n->rooms[i], now), gone = n->creator_gone[i];
    if (idle > n->cfg.room_idle_s) close_room(n, i, 0, "idle");
    /* no clients, and its creator left: empty since the later of the two, for the grace */
    else if (gone > 0 && idle > n->cfg.room_grace_s && now - gone > n->cfg.room_grace_s)
      close_room(n, i, 0, "abandoned");
  }
}

void net_rooms_creator_gone(NetServer *n, int id, double now) {
  for (int i = 1; i < n->n_rooms; i++)
    if (n->creator[i] == id) n->creator_gone[i] = now;
}

int net_rooms_json(NetServer *n, char *buf, size_t cap) {
  RoomSummary list[NET_ROOMS_MAX];
  for (int i = 0; i < n->n_rooms; i++) list[i] = room_info(n->rooms[i]);
  return codec_encode_rooms(buf, cap, list, n->n_rooms, 0, NULL);
}

void net_rooms_destroy(NetServer *n) {
  for (NetSession *s = n->sessions; s; s = s->next) s->room = NULL;
  for (int i = 0; i < n->n_rooms; i++) room_destroy(n->rooms[i]);
  n->n_rooms = 0;
}
