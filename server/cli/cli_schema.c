/* `mmsim schema NAME`: the JSON Schema of a document, generated from its field table (issue
 * 20); the shipped files under docs/ and protocol/schema/ are its output. */
#include "cli/cli.h"
#include "codec/schema.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f) {
  int n;
  const CodecSchema *s = codec_schemas(&n);
  fprintf(f, "usage: mmsim schema NAME\nPrints the JSON Schema of a document or a client message, from the codec's field tables.\nNAME:");
  for (int i = 0; i < n; i++) fprintf(f, " %s", s[i].name);
  fprintf(f, "\n");
}

int cli_schema(int argc, char **argv) {
  if (argc == 2 && strcmp(argv[1], "--help") == 0) return usage(stdout), 0;
  if (argc != 2) return usage(stderr), 2;
  cJSON *o = codec_schema(argv[1]);
  if (!o) {
    fprintf(stderr, "mmsim schema: no document called '%s'\n", argv[1]);
    usage(stderr);
    return 2;
  }
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  if (!text) return fprintf(stderr, "mmsim schema: out of memory\n"), 1;
  /* cJSON indents with tabs and writes "key":<tab>value; a string holds no raw tab (it is
   * escaped), so every tab is layout: two spaces of indent, or one after a colon */
  for (const char *c = text; *c; c++) {
    if (*c != '\t') putchar(*c);
    else fputs(c > text && c[-1] == ':' ? " " : "  ", stdout);
  }
  putchar('\n');
  free(text);
  return 0;
}
