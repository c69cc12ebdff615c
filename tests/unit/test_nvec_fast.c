/* IDA's vector kernels built with the project's flags (server/sim/nvec_fast.c, issues 20 and
 * 22): on random vectors of the closed loop's sizes (rigid robots, the LAR on lumped tethers),
 * with every special case of SUNDIALS' serial vector (coefficients 1, -1, 0, a = b, a = -b, the
 * result in place of x or y), each operation nvf_use installs gives what SUNDIALS' own serial
 * kernel gives, bit for bit — the linear combination what its fallback (a scale, then linear
 * sums) gives; clones keep the operations. */
#include "testutil.h"

#include "sim/nvec_fast.h"

static void randomize(N_Vector v, uint64_t *rng) {
  realtype *d = N_VGetArrayPointer(v);
  for (sunindextype i = 0; i < N_VGetLength(v); i++) d[i] = test_uniform(rng, -1e3, 1e3) * exp(test_uniform(rng, -20, 20));
}

static void same_bits(N_Vector a, N_Vector b) {
  assert_memory_equal(N_VGetArrayPointer(a), N_VGetArrayPointer(b), sizeof(realtype) * (size_t)N_VGetLength(a));
}

static void same_number(realtype a, realtype b) { assert_memory_equal(&a, &b, sizeof a); }

/* the linear sums, in place of y and of x too */
static void linear_sums(N_Vector f, N_Vector x, N_Vector y, N_Vector z, N_Vector z0, double a, double b) {
  N_VLinearSum_Serial(a, x, b, y, z0);
  f->ops->nvlinearsum(a, x, b, y, z);
  same_bits(z, z0);
  for (int in = 0; in < 2; in++) {
    N_Vector t = N_VClone(x), t0 = N_VClone(x);
    N_VScale_Serial(1.0, in ? x : y, t);
    N_VScale_Serial(1.0, in ? x : y, t0);
    if (in) {
      N_VLinearSum_Serial(a, t0, b, y, t0);
      f->ops->nvlinearsum(a, t, b, y, t);
    } else {
      N_VLinearSum_Serial(a, x, b, t0, t0);
      f->ops->nvlinearsum(a, x, b, t, t);
    }
    same_bits(t, t0);
    N_VDestroy(t);
    N_VDestroy(t0);
  }
}

/* z = sum c_k X_k, X_0 = z or not, against SUNDIALS' fallback on plain serial vectors */
static void linear_combination(N_Vector f, N_Vector *X, int nvec, double *c, uint64_t *rng) {
  for (int z_first = 0; z_first < 2; z_first++) {
    N_Vector z = N_VClone(f), z0 = N_VClone(X[1]);   /* z0 a plain serial vector */
    randomize(z, rng);
    N_VScale_Serial(1.0, z, z0);
    N_Vector Xf[9], X0[9];
    for (int k = 0; k < nvec; k++) Xf[k] = X0[k] = X[k];
    if (z_first) {
      Xf[0] = z;
      X0[0] = z0;
    }
    assert_int_equal(f->ops->nvlinearcombination(nvec, c, Xf, z), 0);
    assert_int_equal(N_VLinearCombination(nvec, c, X0, z0), 0);
    same_bits(z, z0);
    N_VDestroy(z);
    N_VDestroy(z0);
  }
}

static void same_as_sundials(void **state) {
  (void)state;
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  uint64_t rng = 11;
  static const int sizes[] = {1, 12, 26, 39, 63, 64, 65, 500, 938};
  for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
    int n = sizes[s];
    N_Vector f0 = N_VNew_Serial(n, ctx), x = N_VNew_Serial(n, ctx), y = N_VNew_Serial(n, ctx);
    N_Vector z = N_VNew_Serial(n, ctx), z0 = N_VNew_Serial(n, ctx), w = N_VNew_Serial(n, ctx);
    N_Vector id = N_VNew_Serial(n, ctx), X[9];
    nvf_use(f0);
    N_Vector f = N_VClone(f0);   /* IDA's vectors are clones of the one it was given */
    assert_ptr_equal(f->ops->nvlinearsum, f0->ops->nvlinearsum);
    assert_ptr_not_equal(f->ops->nvlinearsum, x->ops->nvlinearsum);
    for (int k = 0; k < 9; k++) X[k] = N_VNew_Serial(n, ctx);
    for (int trial = 0; trial < 10; trial++) {
      double r = test_uniform(&rng, -3, 3);
      double coef[][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}, {1, r}, {r, 1}, {-1, r}, {r, -1}, {r, r}, {r, -r}, {0, r}, {r, 0}, {0, 0},
                          {r, test_uniform(&rng, -3, 3)}};
      randomize(x, &rng);
      randomize(y, &rng);
      randomize(w, &rng);
      for (int i = 0; i < n; i++) NV_Ith_S(id, i) = test_uniform(&rng, 0, 1) < 0.5 ? 0.0 : 1.0;
      for (size_t c = 0; c < sizeof coef / sizeof coef[0]; c++) {
        double a = coef[c][0], b = coef[c][1];
        linear_sums(f, x, y, z, z0, a, b);
        N_VScale_Serial(a, x, z0);
        f->ops->nvscale(a, x, z);
        same_bits(z, z0);
        N_VConst_Serial(a, z0);
        f->ops->nvconst(a, z);
        same_bits(z, z0);
        N_VAddConst_Serial(x, a, z0);
        f->ops->nvaddconst(x, a, z);
        same_bits(z, z0);
      }
      N_VProd_Serial(x, y, z0);
      f->ops->nvprod(x, y, z);
      same_bits(z, z0);
      N_VDiv_Serial(x, y, z0);
      f->ops->nvdiv(x, y, z);
      same_bits(z, z0);
      N_VAbs_Serial(x, z0);
      f->ops->nvabs(x, z);
      same_bits(z, z0);
      N_VInv_Serial(x, z0);
      f->ops->nvinv(x, z);
      same_bits(z, z0);
      same_number(f->ops->nvdotprod(x, y), N_VDotProd_Serial(x, y));
      same_number(f->ops->nvmaxnorm(x), N_VMaxNorm_Serial(x));
      same_number(f->ops->nvwsqrsumlocal(x, w), N_VWSqrSumLocal_Serial(x, w));
      same_number(f->ops->nvwrmsnorm(x, w), N_VWrmsNorm_Serial(x, w));
      same_number(f->ops->nvwsqrsummasklocal(x, w, id), N_VWSqrSumMaskLocal_Serial(x, w, id));
      same_number(f->ops->nvwrmsnormmask(x, w, id), N_VWrmsNormMask_Serial(x, w, id));
      for (int nvec = 1; nvec <= 9; nvec++) {
        double c[9];
        for (int k = 0; k < nvec; k++) {
          randomize(X[k], &rng);
          c[k] = k == 1 ? 1.0 : test_uniform(&rng, -3, 3);
        }
        linear_combination(f, X, nvec, c, &rng);
      }
    }
    for (int k = 0; k < 9; k++) N_VDestroy(X[k]);
    N_VDestroy(f);
    N_VDestroy(f0);
    N_VDestroy(x);
    N_VDestroy(y);
    N_VDestroy(z);
    N_VDestroy(z0);
    N_VDestroy(w);
    N_VDestroy(id);
  }
  SUNContext_Free(&ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_as_sundials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
