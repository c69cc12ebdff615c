/* A disturbance's measured force record from a scenario: inline "rows" or a csv "file" (relative
 * to the scenario's folder), m = 3 or 6 components per row (scenario_json.c reads the rest). */
#include "codec/codec.h"

#include <stdlib.h>
#include <string.h>

/* "rows": [[t, fx, fy, tau], ...] (m = 3) or [[t, fx, fy, fz, mx, my, mz], ...] (m = 6) into a
 * heap record */
int codec_force_rows_from_json(const cJSON *rows, const char *path, int m, ForceSeries *fs, char *err, size_t errlen) {
  size_t n, i = 0;
  if (!cJSON_IsArray(rows) || cJSON_GetArraySize(rows) < 1) {
    codec_errorf(err, errlen, "%s: expected a non-empty array of %s rows", path,
                 m == 6 ? "[t, fx, fy, fz, mx, my, mz]" : "[t, fx, fy, tau]");
    return -1;
  }
  n = (size_t)cJSON_GetArraySize(rows);
  fs->t = malloc(n * sizeof *fs->t);
  fs->F = malloc((size_t)m * n * sizeof *fs->F);
  fs->n = 0;
  fs->m = m;
  if (!fs->t || !fs->F) {
    codec_errorf(err, errlen, "%s: out of memory", path);
    goto fail;
  }
  for (const cJSON *c = rows->child; c; c = c->next, i++) {
    double v[1 + DIST_MAX_AXES];
    char p[128];
    codec_errorf(p, sizeof p, "%s[%zu]", path, i);
    if (codec_read_numbers(c, p, v, m + 1, err, errlen)) goto fail;
    if (i > 0 && v[0] < fs->t[i - 1]) {
      codec_errorf(err, errlen, "%s: time goes backwards (%g after %g)", p, v[0], fs->t[i - 1]);
      goto fail;
    }
    fs->t[i] = v[0];
    memcpy(&fs->F[(size_t)m * i], &v[1], (size_t)m * sizeof v[1]);
  }
  fs->n = n;
  return 0;
fail:
  forceseries_free(fs);
  return -1;
}

int codec_force_file_read(const char *file, const char *path, const char *base_dir, int m, ForceSeries *fs, char *err,
                          size_t errlen) {
  char full[4096], msg[512], *text = NULL;
  size_t len = 0;
  int rc;
  if (file[0] == '/' || !base_dir || !base_dir[0]) codec_errorf(full, sizeof full, "%s", file);
  else codec_errorf(full, sizeof full, "%s/%s", base_dir, file);
  if (codec_read_file(full, file, &text, &len, msg, sizeof msg)) {
    codec_errorf(err, errlen, "%s: %s", path, msg);
    return -1;
  }
  rc = forceseries_parse(text, len, m, fs, msg, sizeof msg);
  free(text);
  if (rc) {
    codec_errorf(err, errlen, "%s: '%s': %s", path, file, msg);
    return -1;
  }
  return 0;
}

