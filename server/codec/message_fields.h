/* Private to server/codec: the shorthands of the server messages' declarations (message_schema.c,
 * message_hello.c). A server message is declared for its schema; frame_json.c writes it (with its
 * templates, or from these tables: below), and tests/unit/test_message_schemas.c proves the two
 * agree. Each macro is one field: key, flags (MR: required), then what its type needs, and its doc. */
#ifndef MMSIM_CODEC_MESSAGE_FIELDS_H
#define MMSIM_CODEC_MESSAGE_FIELDS_H

#include <math.h>
#include "codec/command_internal.h"
#include "codec/fields.h"
#include "codec/schema.h"

#define MR FIELD_REQ
#define M_NUM(k, fl, d) {.key = k, .type = FT_NUM, .flags = fl, .doc = d}
#define M_POS(k, fl, d) {.key = k, .type = FT_NUM, .flags = fl, .hi = INFINITY, .doc = d}          /* >= 0 */
#define M_GT0(k, fl, d) {.key = k, .type = FT_NUM, .flags = (fl) | FIELD_GT, .hi = INFINITY, .doc = d}   /* > 0 */
#define M_INT(k, fl, d) {.key = k, .type = FT_INT, .flags = fl, .doc = d}
#define M_NAT(k, fl, lo_, d) {.key = k, .type = FT_INT, .flags = fl, .lo = lo_, .hi = INFINITY, .doc = d}   /* >= lo */
#define M_BOOL(k, fl, d) {.key = k, .type = FT_BOOL, .flags = fl, .doc = d}
#define M_TEXT(k, fl, d) {.key = k, .type = FT_HOOK, .flags = fl, .hook = &fields_text_hook, .doc = d}  /* any string */
#define M_STR(k, fl, n_, d) {.key = k, .type = FT_STR, .flags = fl, .n = n_, .doc = d}   /* 1 to n - 1 characters */
#define M_ROOM(k, fl, d) {.key = k, .type = FT_STR, .flags = fl, .n = 32, .chars = "A-Za-z0-9_-", .doc = d}
#define M_ENUM(k, fl, nm, d) {.key = k, .type = FT_ENUM, .flags = fl, .names = nm, .doc = d}
#define M_VEC(k, fl, n_, d) {.key = k, .type = FT_VEC, .flags = fl, .n = n_, .doc = d}
#define M_VEC36(k, fl, d) {.key = k, .type = FT_VEC, .flags = fl, .n = 3, .n2 = 6, .doc = d}    /* 3 or 6 numbers */
#define M_VECS(k, fl, lo_, hi_, d) {.key = k, .type = FT_VEC, .flags = (fl) | FIELD_UPTO, .n = lo_, .n2 = hi_, .doc = d}
#define M_OBJ(k, fl, t, d) {.key = k, .type = FT_OBJ, .flags = fl, .sub = &(t), .doc = d}
#define M_LIST(k, fl, lo_, n_, t, d) {.key = k, .type = FT_LIST, .flags = fl, .lo = lo_, .n = n_, .sub = &(t), .doc = d}
#define M_MAP(k, fl, n_, t, req, d) {.key = k, .type = FT_MAP, .flags = fl, .n = n_, .sub = &(t), .names = req, .doc = d}
#define M_ONEOF(k, fl, alts_, d) {.key = k, .type = FT_ONEOF, .flags = fl, .alts = alts_, .n_alts = FIELDS_N(alts_), .doc = d}
#define M_FAILURE(k, fl) {.key = k, .type = FT_HOOK, .flags = (fl) | FIELD_NULL, .hook = &fields_text_hook, \
                       .doc = "the solver's message while failed, else null"}
#define M_ID {.key = "id", .type = FT_HOOK, .hook = &codec_id_hook, .doc = "request id, echoed by the reply"}
#define M_TABLE(f, doc) {f, FIELDS_N(f), 0, doc, NULL, NULL, NULL}
/* a table of the fields given, declared in one (its doc first); a list of the names given, NULL-terminated */
#define M_FIELDS(doc, ...) {(const Field[]){__VA_ARGS__}, FIELDS_N(((const Field[]){__VA_ARGS__})), 0, doc, NULL, NULL, NULL}
#define M_NAMES(...) ((const char *const[]){__VA_ARGS__, NULL})
#define M_TYPE(name) M_ENUM("type", MR, M_NAMES(name), NULL)

/* A table whose every field has M_AT(key, offset) as its key is also the writer's (frame_json.c's
 * put_fields: an event's members, a room of the list), each member from the struct at offset:
 * FT_NUM a double (%.9g; with M_CJSON in its flags as cJSON prints it), FT_INT and FT_BOOL an int,
 * FT_STR, FT_ENUM and a text a const char * (NULL: an optional member is left out, a required name
 * is names[def], a required text ""; FIELD_NULL: null for NULL and ""), FT_OBJ a const char * of
 * JSON text (NULL: null). Tables without offsets are written by templates. */
#define M_AT(k, off_) k, .off = (off_)
#define M_CJSON 0x10000u

/* items of lists: a boolean, 3 and 6 numbers */
extern const FieldTable codec_msg_bool_item, codec_msg_vec3_item, codec_msg_vec6_item;
/* the short form's poses of macro and micro: {x, y, phi_deg} and {x, y, psi_deg} (m, deg) */
extern const FieldTable codec_msg_macro_pose, codec_msg_micro_pose;
/* a waypoint of the short form: t and those two poses */
extern const FieldTable codec_msg_planar_wp;
/* a room's id, name, clock, t, clients, failed, run_state, failure, lap and kind (the room list's; hello's
 * room is the first three) */
extern const Field codec_msg_room_f[];
/* (resolvers, stages and the kinds a client sends are command_internal.h's names, a scenario's
 * disturbance kinds codec.h's codec_dist_kinds) */
extern const char *const codec_msg_clocks[], *const codec_msg_run_states[], *const codec_msg_pause_reasons[];
#define M_RUN_STATE_DOC "realtime: running, paused, ended (held at the end) or failed; lock-step: ready, stepping (a long " \
                        "step in progress), ended or failed"
#define M_GAIN3_DOC "3 (planar: x, y, angle)"
#define M_GAIN6_DOC "6 (spatial rooms: x, y, z, about x, y, z)"

#endif
