/* run.csv columns and summary.json groups of catenary cables (cli_catenary.h). */
#include "cli/cli_catenary.h"

#include <stdlib.h>
#include <string.h>

void catcsv_header(FILE *f, const Robot *r) {
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model != ROBOT_CABLE_RIGID) fprintf(f, ",L0_%d_m,T_B_%d_N,sag_%d_m", i, i, i);
}

void catcsv_row(FILE *f, const Robot *r, const SpatialFrame *fr) {
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model == ROBOT_CABLE_CATENARY)
      fprintf(f, ",%.15g,%.15g,%.15g", fr->cat[i].L0, fr->cat[i].T_B, catenary_sag(&fr->cat[i]));
    else if (r->cable[i].model == ROBOT_CABLE_LUMPED)   /* issue 22: the lumped line's, of its nodes */
      fprintf(f, ",%.15g,%.15g,%.15g", fr->lump_L0[i], fr->lump_TB[i], fr->lump_sag[i]);
}

int catsum_write(FILE *f, const Summary *s, const Robot *r) {
  /* the summary's object without its closing brace, then the cables' and the bodies' names */
  char *buf = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&buf, &len);
  if (!m) return -1;
  int bad = summary_write_json(s, m);
  if (fclose(m) != 0 || bad || len < 3) {
    free(buf);
    return -1;
  }
  fwrite(buf, 1, len - 3, f);   /* drop "\n}\n" */
  free(buf);
  fputs(",\n  \"cable_names\": [", f);
  for (int i = 0; i < r->n_cables; i++) {
    if (i) fputs(", ", f);
    summary_put_string(f, r->cable[i].name);
  }
  fputs("],\n  \"body_names\": [", f);
  for (int j = 0; j < r->n_bodies; j++) {
    if (j) fputs(", ", f);
    summary_put_string(f, r->body[j].name);
  }
  fputs("]\n}\n", f);
  return ferror(f) ? -1 : 0;
}
