/* The closed loop's vector operations (server/sim/spatial_nvec.c, issue 20): on random vectors
 * of the closed loop's sizes, with every special case of SUNDIALS' serial vector (coefficients
 * 1, -1, 0, a = b, a = -b, the result in place of x or y), linear sums, scalings, weighted sums
 * of squares and rms norms are N_VLinearSum_Serial's, N_VScale_Serial's,
 * N_VWSqrSumLocal_Serial's and N_VWrmsNorm_Serial's bit for bit; clones keep the operations. */
#include "testutil.h"

#include "sim/spatial_sim_impl.h"

static void randomize(N_Vector v, uint64_t *rng) {
  realtype *d = N_VGetArrayPointer(v);
  for (sunindextype i = 0; i < N_VGetLength(v); i++) d[i] = test_uniform(rng, -1e3, 1e3) * exp(test_uniform(rng, -20, 20));
}

static void same_bits(N_Vector a, N_Vector b) {
  assert_memory_equal(N_VGetArrayPointer(a), N_VGetArrayPointer(b), sizeof(realtype) * (size_t)N_VGetLength(a));
}

static void same_as_sundials(void **state) {
  (void)state;
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  uint64_t rng = 11;
  static const int sizes[] = {1, 12, 26, 39, 500};
  for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
    int n = sizes[s];
    N_Vector f = ssim_new_vector(n, ctx), x = N_VNew_Serial(n, ctx), y = N_VNew_Serial(n, ctx);
    N_Vector z = N_VNew_Serial(n, ctx), z0 = N_VNew_Serial(n, ctx), w = N_VNew_Serial(n, ctx);
    N_Vector fc = N_VClone(f);   /* IDA's vectors are clones of the one it was given */
    assert_ptr_equal(fc->ops->nvlinearsum, f->ops->nvlinearsum);
    assert_ptr_not_equal(fc->ops->nvlinearsum, x->ops->nvlinearsum);
    for (int trial = 0; trial < 20; trial++) {
      double r = test_uniform(&rng, -3, 3);
      double coef[][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}, {1, r}, {r, 1}, {-1, r}, {r, -1}, {r, r}, {r, -r}, {0, r}, {r, 0}, {0, 0},
                          {r, test_uniform(&rng, -3, 3)}};
      randomize(x, &rng);
      randomize(y, &rng);
      randomize(w, &rng);
      for (size_t c = 0; c < sizeof coef / sizeof coef[0]; c++) {
        double a = coef[c][0], b = coef[c][1];
        N_VLinearSum_Serial(a, x, b, y, z0);
        fc->ops->nvlinearsum(a, x, b, y, z);
        same_bits(z, z0);
        for (int in = 0; in < 2; in++) {   /* in place of y (y <- a x + y), then of x */
          N_Vector t = N_VClone(x), t0 = N_VClone(x);
          N_VScale_Serial(1.0, in ? x : y, t);
          N_VScale_Serial(1.0, in ? x : y, t0);
          if (in) {
            N_VLinearSum_Serial(a, t0, b, y, t0);
            fc->ops->nvlinearsum(a, t, b, y, t);
          } else {
            N_VLinearSum_Serial(a, x, b, t0, t0);
            fc->ops->nvlinearsum(a, x, b, t, t);
          }
          same_bits(t, t0);
          N_VDestroy(t);
          N_VDestroy(t0);
        }
        N_VScale_Serial(a, x, z0);
        fc->ops->nvscale(a, x, z);
        same_bits(z, z0);
      }
      realtype s0 = N_VWSqrSumLocal_Serial(x, w), s1 = fc->ops->nvwsqrsumlocal(x, w);
      assert_memory_equal(&s0, &s1, sizeof s0);
      s0 = N_VWrmsNorm_Serial(x, w);
      s1 = fc->ops->nvwrmsnorm(x, w);
      assert_memory_equal(&s0, &s1, sizeof s0);
    }
    N_VDestroy(fc);
    N_VDestroy(f);
    N_VDestroy(x);
    N_VDestroy(y);
    N_VDestroy(z);
    N_VDestroy(z0);
    N_VDestroy(w);
  }
  SUNContext_Free(&ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_as_sundials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
