/* `mmsim run --replay FILE`: a session recorded by `mmsim serve --record`, replayed headless, for
 * a room of either form. Its scenario line (the short form's, translated at load as `mmsim run`
 * does, or the body-named one), then its commands at the simulation times they took effect
 * through the room's own replay of a line (room_replay_line_spatial), so that run.csv comes out
 * as the server's --record-csv did; summary.json by the reduction of `mmsim run`. Wiring only. */
#include "cli/args.h"
#include "cli/cli_run.h"
#include "cli/run_view.h"
#include "codec/codec.h"
#include "codec/command_record.h"
#include "room/apply.h"
#include "sim/sim.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The recording's first line into sd (a short-form scenario translated); *short_form: it was the
 * short form. 0 ok; 2 or 3 with err. */
static int read_scenario(const char *line, ssize_t len, SpatialDef *sd, int *short_form, char *err, size_t errlen) {
  static RecordLine rl;   /* a Command: 9 kB */
  static SimDef def;
  char msg[1024];
  CommandLimits lim = codec_command_limits(1e300);
  if (len <= 0) return snprintf(err, errlen, "line 1: empty file (expected the scenario line)"), 2;
  if (codec_record_parse(line, (size_t)len, &lim, &rl, &def, sd, msg, sizeof msg))
    return snprintf(err, errlen, "line 1: %s", msg), 2;
  if (rl.kind != REC_SCENARIO) return snprintf(err, errlen, "line 1: expected the scenario line"), 2;
  if (!(*short_form = !rl.spatial)) return 0;
  int rc = ssim_def_from_planar(&def, sd, msg, sizeof msg) ? snprintf(err, errlen, "solver failure: %s", msg), 3 : 0;
  codec_scenario_free(&def);
  return rc;
}

int cli_run_replay(const RunOpts *o) {
  static RecordLine rl;
  SpatialDef *sd = calloc(1, sizeof *sd);
  SpatialSim *sim = NULL;
  SrunnerAcc acc;
  RunView v = {0};
  FILE *in = fopen(o->replay, "r");
  const char *dir = o->out_dir ? o->out_dir : ".";
  char *line = NULL, err[2048], failure[512] = "";
  size_t cap = 0;
  long lineno = 1, n_commands = 0, n_diverged = 0;
  int rc = 2, ended = 0, short_form = 0;
  SpatialSampler smp = {0};
  if (!in || !sd) {
    fprintf(stderr, "mmsim run: --replay '%s': %s\n", o->replay, sd ? strerror(errno) : "out of memory");
    goto done;
  }
  ssize_t len = getline(&line, &cap, in);
  if ((rc = read_scenario(line, len, sd, &short_form, err, sizeof err)) != 0) {
    if (rc == 3) fprintf(stderr, "mmsim run: --replay: %s\n", err);
    else fprintf(stderr, "mmsim run: --replay '%s': %s\n", o->replay, err);
    goto done;
  }
  rc = 2;
  CommandLimits lim = codec_command_limits(sd->force_limit);
  if (cli_make_dirs(dir)) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", dir, strerror(errno));
    goto done;
  }
  if (run_view_open(&v, short_form, &sd->robot, dir, 0)) goto done;
  if (!(sim = ssim_create(sd, err, sizeof err))) {
    fprintf(stderr, "mmsim run: --replay: solver failure: %s\n", err);
    rc = 3;
    goto done;
  }
  srunner_acc_init(&acc, sim);
  v.acc = &acc;
  smp.rate_hz = sd->output_rate;
  smp.row = run_view_row;
  smp.user = &v;
  room_ssampler_restart(&smp, sim);
  while (!ended && (len = getline(&line, &cap, in)) > 0) {
    CommandError e;
    lineno++;
    if (len == 1 && line[0] == '\n') continue;
    if (codec_record_parse(line, (size_t)len, &lim, &rl, NULL, NULL, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: %s\n", o->replay, lineno, err);
      goto done;
    }
    const SpatialFrame *f = ssim_frame(sim);
    if (rl.t < f->t) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: t = %.17g is before the simulation's %.17g\n", o->replay,
              lineno, rl.t, f->t);
      goto done;
    }
    /* the room's own replay of a line: advance to its time, then its command or restart */
    if (rl.kind == REC_END) ended = 1;
    if (rl.kind == REC_COMMAND) n_commands++;
    /* the session ended failed when a failure is its last change: the replay stops at the failure's
     * last good state (the failing step is not replayed), a later command or restart ran it again */
    if (rl.kind == REC_FAILURE) snprintf(failure, sizeof failure, "%s", rl.message);
    if (rl.kind == REC_COMMAND || rl.kind == REC_RESTART) failure[0] = '\0';
    if (room_replay_line_spatial(sim, &smp, &rl, sd->output_rate, &lim, short_form, &e) != 0) {
      fprintf(stderr, "mmsim run: --replay: line %ld: %s at t = %.9g failed on replay: %s\n", lineno,
              rl.kind == REC_RESTART ? "restart" : codec_command_name(rl.cmd.type), rl.t,
              e.message[0] ? e.message : ssim_error(sim));
      n_diverged++;
    }
  }
  if (!ended) fprintf(stderr, "mmsim run: --replay '%s': no end line (the server did not stop cleanly?); "
                              "replayed up to the last line\n", o->replay);
  Summary sum;
  summary_init(&sum, sd->name);
  srunner_acc_summary(&sum, &acc, ssim_frame(sim), ssim_def(sim));
  if (!short_form) srunner_acc_bodies(&sum, &acc, ssim_def(sim));
  srunner_method_summary(&sum, sim);
  if (ssim_frame(sim)->failed || failure[0]) {
    snprintf(sum.status, sizeof sum.status, "failed");
    snprintf(sum.message, sizeof sum.message, "%s", ssim_frame(sim)->failed ? ssim_error(sim) : failure);
    summary_set(&sum, "solver.failed", 1.0);
  }
  if ((smp.failed | run_view_close_csv(&v)) != 0 || run_view_summary(&v, dir, &sum)) {
    fprintf(stderr, "mmsim run: writing the outputs in '%s' failed\n", dir);
    rc = 1;
    goto done;
  }
  printf("%s: replayed %ld commands of '%s', %ld rows, t = %.9g s at the end\n", sd->name, n_commands, o->replay,
         acc.n, ssim_frame(sim)->t);
  rc = cli_run_asserts(o, &sum);
  if (n_diverged) {
    fprintf(stderr, "mmsim run: --replay: %ld commands the server had accepted failed on replay\n", n_diverged);
    rc = 1;
  }
done:
  run_view_free(&v);
  free(line);
  if (in) fclose(in);
  ssim_destroy(sim);
  if (sd) codec_spatial_scenario_free(sd);
  free(sd);
  return rc;
}
