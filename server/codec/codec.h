/* JSON <-> structs: model parameters, robots, scenarios of both forms, a model state and its
 * stage results. The only layer that uses cJSON. Every reader fills err with a message that names the field
 * path (`params.M: must be > 0 (got -1)`, `disturbances[1].F: expected an array of 3 numbers`).
 * File formats: docs/scenario.md. */
#ifndef MMSIM_CODEC_H
#define MMSIM_CODEC_H

#include <stddef.h>
#include <cjson/cJSON.h>
#include "model/model.h"
#include "model/lumped.h"
#include "model/spatial.h"
#include "sim/sim.h"
#include "sim/spatial_sim.h"

/* ---- model parameters (params_json.c) ----------------------------------------------------
 * Table 1's keys (param_table: SI, angles in degrees), every one optional; the result then has
 * to pass model_check_params. Messages start with "params.". */

/* Override only the keys present in obj on top of *p (all-or-nothing: *p is unchanged on
 * error). 0 ok, -1 with err. */
int codec_params_update(const cJSON *obj, ModelParams *p, char *err, size_t errlen);

/* Every key, in the order above. NULL if out of memory; release with cJSON_Delete. */
cJSON *codec_params_to_json(const ModelParams *p);

/* Read a params file (one JSON object, over Table 1's defaults). Messages start with the file name. */
int codec_load_params_file(const char *path, ModelParams *out, char *err, size_t errlen);

/* ---- the short form of scenarios (scenario_json.c; docs/scenario.md) ----------------------
 * Read over sim_default_def() (a "trajectory" or "disturbances" given replaces the default one
 * whole), then checked by sim_check_def. */

/* base_dir: folder that csv "file" paths are relative to (NULL = the working directory).
 * On success *out owns the csv rows of its disturbances: release them with
 * codec_scenario_free. On error returns -1 and leaves *out untouched. */
int codec_scenario_from_json(const cJSON *obj, SimDef *out, const char *base_dir, char *err,
                             size_t errlen);

/* Every field written explicitly; gusts as explicit components, csv records inline as
 * "rows". codec_scenario_from_json(codec_scenario_to_json(def)) gives def back.
 * NULL if out of memory; release with cJSON_Delete. */
cJSON *codec_scenario_to_json(const SimDef *def);

/* Load a scenario file; csv files are looked up next to it. Messages start with the path. (Saving:
 * codec_write_new_file of codec_scenario_to_json.) */
int codec_load_scenario_file(const char *path, SimDef *out, char *err, size_t errlen);

/* Release the csv rows owned by def's disturbances (dist_free on each). NULL-safe. */
void codec_scenario_free(SimDef *def);

/* ---- a model state and the stage results, for `mmsim model` (params_json.c) -------------- */

/* One state of the model with its inputs: SI, radians, layouts of model.h. */
typedef struct CodecModelState {
  double q[MODEL_NQ], qd[MODEL_NQ], qdd[MODEL_NQ];   /* m, rad; m/s, rad/s; m/s^2, rad/s^2 */
  double tau[MODEL_NT];                              /* N: tau_A (4) then tau_a (4) */
  double F_D[3], F_d[3];                             /* N, N, N*m on macro, micro */
} CodecModelState;

/* {"q":[6], "qd":[6], "qdd":[6], "tau_A":[4], "tau_a":[4], "F_D":[3], "F_d":[3]} as JSON text (len
 * bytes, need not be NUL-terminated): "q" is required, the rest default to zeros. Messages start
 * with "state.". */
int codec_model_state_parse(const char *text, size_t len, CodecModelState *out, char *err,
                            size_t errlen);

/* Stage results at one state, the way `mmsim model` prints them (filled by short_eval,
 * sim/short_eval.h: the short form's view of the one model) */
typedef struct CodecModelEval {
  const ModelData *d;                    /* lengths, rates, accelerations and Jacobians of the cables */
  double alpha[MODEL_NC], beta[MODEL_NC];                /* the cables' angles (rad) */
  double residual[MODEL_NQ];                             /* the dynamics' residual */
  double mass[MODEL_NQ * MODEL_NQ], bias[MODEL_NQ];      /* mass matrix and bias, row-major */
  double J_t[MODEL_NT * MODEL_NQ];                       /* the total Jacobian, row-major */
} CodecModelEval;

/* {"L","alpha","l","beta","Ld","alphad","ld","betad","Ldd","alphadd","ldd","betadd": [4],
 *  "J_M","J_m","J_Mm": 4x3 rows, "J_t": 8x6 rows, "residual": [6], "mass_matrix": 6x6 rows,
 *  "bias": [6]}. NULL if out of memory. */
cJSON *codec_model_eval_to_json(const CodecModelEval *ev);

/* ---- field readers shared by the codec files (params_json.c) ------------------------------
 * path is the field path used in messages ("disturbances[0].F"); key joins as path.key
 * (or key alone when path is ""). All return 0 ok, -1 with err. */

/* snprintf into buf (NULL-safe); field paths are truncated on purpose if ever that long.
 * Returns -1, so that `return codec_errorf(err, errlen, ...)` reports a failure. */
int codec_errorf(char *buf, size_t n, const char *format, ...);

/* obj must be an object whose keys (case-sensitive) are all in the NULL-terminated list
 * allowed, each at most once. */
int codec_check_keys(const cJSON *obj, const char *path, const char *const allowed[], char *err,
                     size_t errlen);
/* A finite number. */
int codec_read_number(const cJSON *item, const char *path, double *out, char *err,
                      size_t errlen);
/* An array of exactly n (<= 64) finite numbers; *out is written only on success. */
int codec_read_numbers(const cJSON *item, const char *path, double *out, int n, char *err,
                       size_t errlen);

/* Whole file into a NUL-terminated heap buffer (release with free()); the message names
 * `shown` ("cannot read 'wind.csv': No such file or directory"). Only a regular file of at
 * most 64 MB (codec_read_file) or max bytes is read; both are checked by fstat before any
 * byte is read, so a device, a FIFO or /proc never blocks (served_file.c). */
int codec_read_file(const char *path, const char *shown, char **text, size_t *len, char *err,
                    size_t errlen);
int codec_read_file_max(const char *path, const char *shown, size_t max, char **text, size_t *len,
                        char *err, size_t errlen);
/* Parse JSON text (len bytes, need not be NUL-terminated; trailing non-blank text is an
 * error): "<what>: malformed JSON at line L, column C". Release *out with cJSON_Delete. */
int codec_parse(const char *text, size_t len, const char *what, cJSON **out, char *err,
                size_t errlen);
/* A JSON file parsed whole (codec_read_file + codec_parse); release *root with cJSON_Delete. */
int codec_read_json_file(const char *path, cJSON **root, char *err, size_t errlen);
/* The folder of path ("." without one, "/" for the root; the place its relative files are looked
 * up), and path's JSON with its folder in dir. */
void codec_dir_of(const char *path, char *dir, size_t n);
int codec_read_json_doc(const char *path, cJSON **root, char *dir, size_t n, char *err, size_t errlen);
int codec_read_json_file_max(const char *path, const char *shown, size_t max, cJSON **root, char *err,
                             size_t errlen);

/* ---- files a client names (served_file.c) ------------------------------------------------
 * A client names a file only by a plain name in one of the server's folders: letters, digits,
 * '-', '_' and '.', not starting with '.', 1..127 bytes (no '/', so no way out of the folder).
 * What it names is read only if it is a regular file of at most CODEC_SERVED_MAX bytes. */
#define CODEC_NAME_MAX 128                 /* bytes of a plain file name, NUL included */
#define CODEC_SERVED_MAX 65536             /* bytes of a file a client names (a message's cap) */
#define CODEC_SERVED_ROBOT_RULE                                                                  \
  "robot: a scenario sent to the server names its robot by a plain file name in the server's "    \
  "robot folder (letters, digits, '-', '_', '.', not starting with '.', 1..127 bytes, \".json\" " \
  "optional) or gives the robot object inline"
/* 1 if s is a plain file name by the rule above. */
int codec_plain_name_ok(const char *s);
/* out = "dir/name", with ".json" after a name that does not end with it: the file a plain name
 * means in a folder (scenarios, robots); cut short to n bytes. */
void codec_json_in_dir(char *out, size_t n, const char *dir, const char *name);
/* A scenario document that will run on the server: a "robot" string must be a plain name,
 * read from robot_dir/NAME(.json) and put inline in place of the string; a name that breaks the
 * rule (or any name when robot_dir is NULL) is refused with CODEC_SERVED_ROBOT_RULE before any
 * file is opened. Other "robot" values are left to the scenario readers. 0 ok, -1 with err. */
int codec_served_robot(cJSON *scenario, const char *robot_dir, char *err, size_t errlen);
/* Print obj (formatted) to a file, with a trailing newline. */
int codec_write_file(const char *path, const cJSON *obj, char *err, size_t errlen);
/* The same, taking obj (deleted here; NULL means a builder ran out of memory). */
int codec_write_new_file(const char *path, cJSON *obj, char *err, size_t errlen);

/* Degrees <-> radians. codec_deg_from_rad returns the shortest decimal (up to 15 digits) that
 * converts back to the same radians, so -135 deg is written as -135. */
double codec_rad_from_deg(double deg);
double codec_deg_from_rad(double rad);

/* ---- robot files (robot_json.c; docs/robot.md) -------------------------------------------
 * codec_robot_table's fields; impossible robots are errors naming the field too
 * ("cables[3].density: must be in [0, 100000] kg/m (got -1)"). */
int codec_robot_from_json(const cJSON *obj, Robot *out, char *err, size_t errlen);
/* Messages start with the path. */
int codec_load_robot_file(const char *path, Robot *out, char *err, size_t errlen);
/* Every field (no description). NULL if out of memory; release with cJSON_Delete. */
cJSON *codec_robot_to_json(const Robot *r);
/* an n x m row-major matrix as an array of n rows; NULL if out of memory */
cJSON *codec_rows(const double *M, int n, int m);
/* A dim-2 robot of the paper's shape as planar parameters, radii and angles rounded to the
 * decimals a person writes (15 digits; degrees), so that robots/paper-2x4rpr.json gives
 * Table 1 exactly. -1 and a message naming the field for any other robot. */
int codec_robot_params(const Robot *r, ModelParams *p, char *err, size_t errlen);

/* ---- a spatial state and its stage results, for `mmsim model --robot` (spatial_json.c) ----
 * A state as text: {"bodies": [{"p": [3], "q": [w, x, y, z], "v", "w", "a", "alpha": [3]}...],
 * "tau": [n_cables], "F_ext": [[fx, fy, fz, mx, my, mz] per body]}: world frame, moments about
 * the CoM; p and q (unit) are required, the rest default to zeros; one body per robot body. A
 * dim-2 robot's is the planar state instead: {"q": [x, y, phi per body], "qd", "qdd": [3 per
 * body], "tau": [n_cables], "F_ext": [[fx, fy, mz] per body]} (m, rad; "q" required), a pose in
 * the plane (z = 0, a rotation phi about z). Messages start with "state."; d's inputs, tau
 * (n_cables) and F_ext (6 per body) are written only on success. */
int codec_spatial_state_parse(const char *text, size_t len, const Robot *r, SpatialData *d, double *tau,
                              double *F_ext, char *err, size_t errlen);
/* One cable's results at a state: its ends and length rates, and by its model a catenary's
 * solution (Irvine's) or a lumped line at rest (issue 22). */
typedef struct CodecCableEval {
  double A[3], B[3], L, Ld, Ldd;
  int model;                        /* ROBOT_CABLE_*: a rigid cable has only the keys above and "model" */
  int segments;                     /* a lumped line's N */
  double L0, T_A, T_B;              /* a lumped line: N l0 and its first and last segments' tensions */
  double F_A[3], F_B[3], sag;       /* the cable's forces on A and B (world; a line's end nodes' weights included) */
  int n_shape;
  double shape[LUMPED_MAX_SEG + 1][3];   /* world points from A to B: a catenary's 17 at s = k L0 / 16, a line's N + 1 nodes */
  double H, V_A, V_B, T_min, K_B[9];     /* a catenary's only (after this): K_B = dF_B/dB at fixed L0 (N/m), row-major */
  int slack;
} CodecCableEval;
/* {"cables": [{"A", "B", "L", "Ld", "Ldd", "model"; a catenary also "L0", "H", "V_A", "V_B",
 * "T_A", "T_B", "F_A", "F_B", "T_min", "slack", "sag", "K_B" (3 rows), "shape"; a lumped line
 * "segments", "L0", "T_A", "T_B", "F_A", "F_B", "sag", "shape"}], "residual": [[6] per body],
 * "W": n rows of n_cables, "mass_matrix": n rows of n, "bias": [n]}, n = 6 n_bodies. For a dim-2
 * robot the rows and columns of the plane only (spatial_dof_rows: fx, fy, mz per body; n = 3
 * n_bodies) and 2-D points and forces. NULL if out of memory. */
cJSON *codec_spatial_eval_to_json(const Robot *r, const CodecCableEval *cab, const double *res, const double *M,
                                  const double *h, const double *W);

/* ---- body-named scenarios (spatial_scenario_json.c; docs/scenario.md) ---------------------
 * codec_scenario_table's fields, by body name; a robot file is looked up as codec_robot_path
 * says. On success *out owns the csv rows of its disturbances: release them with
 * codec_spatial_scenario_free. */
int codec_spatial_scenario_from_json(const cJSON *obj, SpatialDef *out, const char *base_dir, char *err,
                                     size_t errlen);
int codec_load_spatial_scenario_file(const char *path, SpatialDef *out, char *err, size_t errlen);
void codec_spatial_scenario_free(SpatialDef *def);
/* codec_scenario_doc_is_spatial of a scenario file (0 when it cannot be read: the planar
 * loader then says why). */
int codec_scenario_is_spatial(const char *path);
/* doc read by its form's reader into def: a SpatialDef (spatial: the body-named form) or a SimDef. */
int codec_scenario_read(const cJSON *doc, const char *base_dir, int spatial, void *def, char *err, size_t errlen);
/* doc read by its form's reader (spatial: the body-named one) and, with full, written back
 * whole into *full (the caller's to delete); nothing else kept. 0 ok, -1 with the reader's message. */
int codec_scenario_probe(const cJSON *doc, const char *base_dir, int spatial, cJSON **full, char *err, size_t errlen);
/* A scenario's "robot": a file name (looked up as codec_robot_path says) or the robot object
 * itself, inline, so that paths into the scenario ("robot.bodies[0].mass", as sweeps use them)
 * reach its fields. Messages start with "robot". */
int codec_scenario_robot(const cJSON *it, const char *base_dir, Robot *out, char *err, size_t errlen);
/* Where a scenario's robot file is (the command line; a server reads only codec_served_robot's
 * names): a plain name (codec_plain_name_ok) is NAME(.json) in codec_robots_dir(base_dir) if readable;
 * else base_dir/file if readable, else file as given. */
int codec_robot_path(const char *file, const char *base_dir, char *out, size_t n);
/* The robot folder of a scenario folder: DIR/../robots ("a/scenarios" -> "a/robots"), or
 * DIR/../../robots when only that exists (a group of scenarios: "a/scenarios/control"). */
int codec_robots_dir(const char *scenario_dir, char *out, size_t n);
/* (A scenario's disturbances are the hook codec_dists_hook of both tables: json_build.h, dist_json.c.) */
/* Every field of a spatial scenario written explicitly, the robot inline:
 * codec_spatial_scenario_from_json(codec_spatial_scenario_to_json(def)) gives def back. NULL
 * if out of memory; release with cJSON_Delete. */
cJSON *codec_spatial_scenario_to_json(const SpatialDef *def);
/* 1 if the scenario document names (or holds) a robot that runs on the spatial machinery (a
 * dim-3 robot, or a dim-2 robot of another shape than the paper's 2x4RPR), else 0 (also when
 * the robot does not load: the planar reader then says why); a robot file is looked up as
 * codec_robot_path says. */
int codec_scenario_doc_is_spatial(const cJSON *doc, const char *base_dir);

/* One body's axes of gains (or omega_n, zeta): 6 numbers (x, y, z, about x, y, z) in 3-D, 3 in
 * 2-D (x, y, the angle: axes 0, 1, 5, the others 0); with scalar_ok one number for every axis.
 * And k written back the same way. */
int codec_body_axes_read(const cJSON *it, const char *path, int dim, int scalar_ok, double k[6], char *err, size_t errlen);
cJSON *codec_body_axes_json(const double k[6], int dim);
/* The names of a controller's "law" (SpatialController.law) and "cable_model", NULL-terminated,
 * for the scenario's reader and set_controller's. */
extern const char *const codec_controller_laws[], *const codec_cable_models[];
/* what "cable_model" means, said in both of its schemas */
#define CODEC_CABLE_MODEL_DOC                                                                                        \
  "the cables the tension distribution assumes: rigid (the default: straight rods, W) or robot (each cable by its own " \
  "model: a catenary robot's winch tensions whose catenary end forces deliver the wrench)"
/* A scenario's "controller" or a set_controller command's (path "controller" or the command's
 * field), controller_json.c: -1 with err naming the field, *out unchanged. */
int codec_controller_from_json(const cJSON *obj, const char *path, const Robot *r, SpatialController *out, char *err,
                               size_t errlen);
/* {"law"[, "omega_n", "zeta" keyed by body]}; NULL if out of memory. */
cJSON *codec_controller_to_json(const Robot *r, const SpatialController *c);
/* codec_controller_from_json of a controller as JSON text (a set_controller's). */
int codec_controller_parse(const char *text, const Robot *r, SpatialController *out, char *err, size_t errlen);

#endif
