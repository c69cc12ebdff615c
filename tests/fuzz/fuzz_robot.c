/* libFuzzer target: a robot file through the JSON parser and the robot loader (docs/robot.md),
 * then, for what loads, the JSON writer, the planar conversion and one evaluation of the
 * spatial model at the home pose: nothing a file says may crash them. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cjson/cJSON.h>

#include "codec/codec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static Robot r;
  static SpatialData d;
  static double res[ROBOT_MAX_DOF];
  char err[512];
  cJSON *root = NULL;
  if (codec_parse((const char *)data, size, "robot", &root, err, sizeof err) != 0) return 0;
  if (codec_robot_from_json(root, &r, err, sizeof err) == 0) {
    ModelParams p;
    cJSON_Delete(codec_robot_to_json(&r));
    (void)codec_robot_params(&r, &p, err, sizeof err);
    spatial_home(&r, &d);
    spatial_kinematics(&r, &d);
    spatial_velocity(&r, &d);
    spatial_residual(&r, &d, NULL, NULL, res);
  }
  cJSON_Delete(root);
  return 0;
}
