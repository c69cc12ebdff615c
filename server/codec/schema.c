/* The list of documents declared in field tables, and their schemas (codec/schema.h). */
#include "codec/schema.h"

#include <string.h>

static const CodecSchema schemas[] = {
  {"robot", "docs/robot.schema.json", "https://mmsim/docs/robot.schema.json", "mmsim robot file", &codec_robot_table},
  {"workspace", "docs/workspace.schema.json", "https://mmsim.example/docs/workspace.schema.json",
   "mmsim workspace spec (docs/workspace.md)", &codec_workspace_table},
  {"tune", "docs/tune.schema.json", "https://mmsim.example/docs/tune.schema.json", "mmsim tune spec (docs/tune.md)",
   &codec_tune_table},
  {"sweep", "docs/sweep.schema.json", "https://mmsim.example/docs/sweep.schema.json", "mmsim sweep spec (docs/sweep.md)",
   &codec_sweep_table},
};

const CodecSchema *codec_schemas(int *n) {
  *n = (int)(sizeof schemas / sizeof schemas[0]);
  return schemas;
}

cJSON *codec_schema(const char *name) {
  for (size_t i = 0; i < sizeof schemas / sizeof schemas[0]; i++)
    if (strcmp(schemas[i].name, name) == 0) return fields_document_schema(schemas[i].table, schemas[i].id, schemas[i].title);
  return NULL;
}
