/* Catenary cables in the JSON the server and `mmsim model` write (issue 21): the per-cable
 * solution of a model evaluation (the curves of a state frame are frame_json.c's). */
#include "codec/codec.h"
#include "model/spatial_cat.h"

int codec_catenary_eval_add(cJSON *eval, const Robot *r, const SpatialData *d, const CatenarySol *sol) {
  cJSON *cables = cJSON_GetObjectItemCaseSensitive(eval, "cables");
  for (int i = 0; i < r->n_cables; i++) {
    cJSON *c = cJSON_GetArrayItem(cables, i);
    int cat = r->cable[i].model == ROBOT_CABLE_CATENARY;
    if (!c || !cJSON_AddStringToObject(c, "model", cat ? "catenary" : "rigid")) return -1;
    if (!cat) continue;
    const CatenarySol *s = &sol[i];
    double ex[3], ez[3], F_A[3], F_B[3], K[9], pts[CATENARY_SHAPE_POINTS][3], rows[CATENARY_SHAPE_POINTS * 3];
    spatial_cat_frame(r, d, i, ex, ez);
    catenary_forces(s, ex, ez, F_A, F_B);
    catenary_stiffness(s, ex, ez, K);
    catenary_shape(s, d->A[i], ex, ez, pts);
    for (int k = 0; k < CATENARY_SHAPE_POINTS * r->dim; k++) rows[k] = pts[k / r->dim][k % r->dim];   /* dim a point */
    cJSON *shape = codec_rows(rows, CATENARY_SHAPE_POINTS, r->dim);
    int ok = cJSON_AddNumberToObject(c, "L0", s->L0) && cJSON_AddNumberToObject(c, "H", s->H) &&
             cJSON_AddNumberToObject(c, "V_A", s->V_A) && cJSON_AddNumberToObject(c, "V_B", s->V_B) &&
             cJSON_AddNumberToObject(c, "T_A", s->T_A) && cJSON_AddNumberToObject(c, "T_B", s->T_B) &&
             cJSON_AddItemToObject(c, "F_A", cJSON_CreateDoubleArray(F_A, r->dim)) &&
             cJSON_AddItemToObject(c, "F_B", cJSON_CreateDoubleArray(F_B, r->dim)) &&
             cJSON_AddNumberToObject(c, "T_min", s->T_min) && cJSON_AddBoolToObject(c, "slack", s->slack) &&
             cJSON_AddNumberToObject(c, "sag", catenary_sag(s)) && cJSON_AddItemToObject(c, "K_B", codec_rows(K, 3, 3)) &&
             shape && cJSON_AddItemToObject(c, "shape", shape);
    if (!ok) return -1;
  }
  return 0;
}

int codec_lumped_eval_add(cJSON *eval, const Robot *r, int i, double L0, double T_A, double T_B, const double F_A[3],
                          const double F_B[3], double sag, const double (*pts)[3]) {
  cJSON *c = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(eval, "cables"), i);
  cJSON *m = c ? cJSON_GetObjectItemCaseSensitive(c, "model") : NULL;
  if (!c) return -1;
  if (m) cJSON_DeleteItemFromObjectCaseSensitive(c, "model");
  cJSON *shape = codec_rows(pts[0], r->cable[i].segments + 1, 3);
  int ok = cJSON_AddStringToObject(c, "model", "lumped") && cJSON_AddNumberToObject(c, "segments", r->cable[i].segments) &&
           cJSON_AddNumberToObject(c, "L0", L0) && cJSON_AddNumberToObject(c, "T_A", T_A) &&
           cJSON_AddNumberToObject(c, "T_B", T_B) && cJSON_AddItemToObject(c, "F_A", cJSON_CreateDoubleArray(F_A, 3)) &&
           cJSON_AddItemToObject(c, "F_B", cJSON_CreateDoubleArray(F_B, 3)) && cJSON_AddNumberToObject(c, "sag", sag) &&
           shape && cJSON_AddItemToObject(c, "shape", shape);
  return ok ? 0 : -1;
}
