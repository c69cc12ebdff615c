/* The outputs of `mmsim inverse` (cli_inverse.c) from the generic study (sim/inverse.h):
 * inverse.csv, summary.json (docs/inverse.md) and Figs 9-14. The short form's scenario keeps the
 * paper's column names and keys (its robot is robot_from_params': bodies macro, micro; cables
 * A1..A4 on body 0, a1..a4 on body 1); a body-named one is named by its robot. */
#ifndef MMSIM_INVERSE_OUT_H
#define MMSIM_INVERSE_OUT_H

#include "sim/inverse.h"

typedef struct InverseOut {
  const Inverse *inv;
  const InverseSample *s;       /* n samples */
  long n;
  const InverseStudy *st;       /* finished */
  double rate;                  /* Hz */
  int short_form;               /* 1: the paper's names */
} InverseOut;

/* Each writes its file(s) in dir: 0 ok, -1 after printing why. */
int inverse_out_csv(const InverseOut *o, const char *dir);
int inverse_out_summary(const InverseOut *o, const char *dir);
int inverse_out_figures(const InverseOut *o, const char *dir);

#endif
