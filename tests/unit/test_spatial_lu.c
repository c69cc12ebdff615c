/* The dense solver of the spatial closed loop (server/sim/spatial_lu.c, issue 20): on random
 * matrices of the closed loop's sizes, with rows to pivot and zero entries, its factors and
 * solutions are SUNLinSol_Dense's, bit for bit; a singular matrix fails the setup the same way;
 * and its solution solves the system. */
#include "testutil.h"

#include <sunlinsol/sunlinsol_dense.h>

#include "sim/spatial_sim_impl.h"

static void fill(SUNMatrix A, int n, uint64_t *rng) {
  realtype *a = SUNDenseMatrix_Data(A);
  for (int k = 0; k < n * n; k++) a[k] = test_uniform(rng, 0, 1) < 0.3 ? 0.0 : test_uniform(rng, -5, 5);
  for (int k = 0; k < n; k++) a[k * n + k] += test_uniform(rng, -1, 1);   /* pivots off the diagonal too */
}

static void same_as_sundials(void **state) {
  (void)state;
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  uint64_t rng = 7;
  static const int sizes[] = {1, 6, 12, 26, 39, 104};
  for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
    int n = sizes[z];
    N_Vector x = N_VNew_Serial(n, ctx), x0 = N_VNew_Serial(n, ctx), b = N_VNew_Serial(n, ctx);
    SUNMatrix A = SUNDenseMatrix(n, n, ctx), A0 = SUNDenseMatrix(n, n, ctx), Ac = SUNDenseMatrix(n, n, ctx);
    SUNLinearSolver S = ssim_dense_solver(x, A, ctx), S0 = SUNLinSol_Dense(x0, A0, ctx);
    assert_non_null(S);
    assert_int_equal(SUNLinSolGetType(S), SUNLINEARSOLVER_DIRECT);
    assert_int_equal(SUNLinSolInitialize(S), 0);
    assert_int_equal(SUNLinSolInitialize(S0), 0);
    for (int trial = 0; trial < 5; trial++) {
      fill(A, n, &rng);
      SUNMatCopy(A, A0);
      SUNMatCopy(A, Ac);
      realtype *bd = N_VGetArrayPointer(b);
      for (int i = 0; i < n; i++) bd[i] = test_uniform(&rng, -10, 10);
      assert_int_equal(SUNLinSolSetup(S, A), SUNLinSolSetup(S0, A0));
      assert_memory_equal(SUNDenseMatrix_Data(A), SUNDenseMatrix_Data(A0), sizeof(realtype) * (size_t)(n * n));
      assert_int_equal(SUNLinSolSolve(S, A, x, b, 0.0), 0);
      assert_int_equal(SUNLinSolSolve(S0, A0, x0, b, 0.0), 0);
      assert_memory_equal(N_VGetArrayPointer(x), N_VGetArrayPointer(x0), sizeof(realtype) * (size_t)n);
      /* A x = b */
      const realtype *xd = N_VGetArrayPointer(x), *a = SUNDenseMatrix_Data(Ac);
      for (int i = 0; i < n; i++) {
        double v = 0, scale = fabs(bd[i]);
        for (int j = 0; j < n; j++) v += a[j * n + i] * xd[j], scale += fabs(a[j * n + i] * xd[j]);
        assert_true(fabs(v - bd[i]) <= 1e-10 * scale);
      }
    }
    /* a singular matrix: both fail the setup, recoverably */
    fill(A, n, &rng);
    realtype *a = SUNDenseMatrix_Data(A);
    for (int i = 0; i < n; i++) a[(n - 1) * n + i] = 0.0;
    SUNMatCopy(A, A0);
    assert_int_equal(SUNLinSolSetup(S, A), SUNLS_LUFACT_FAIL);
    assert_int_equal(SUNLinSolSetup(S0, A0), SUNLS_LUFACT_FAIL);
    assert_int_equal(SUNLinSolLastFlag(S), SUNLinSolLastFlag(S0));
    SUNLinSolFree(S);
    SUNLinSolFree(S0);
    SUNMatDestroy(A);
    SUNMatDestroy(A0);
    SUNMatDestroy(Ac);
    N_VDestroy(x);
    N_VDestroy(x0);
    N_VDestroy(b);
  }
  SUNContext_Free(&ctx);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(same_as_sundials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
