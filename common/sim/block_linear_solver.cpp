#include "sim/block_linear_solver.hpp"

#include "sim/finite.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <Eigen/LU>

namespace softloop::sim {

namespace {

struct Content {
  explicit Content(int size) : n(size), S(size, size), lu(size), rhs(size) {}
  int n;
  Eigen::MatrixXd S;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::VectorXd rhs;
};

Content& content(SUNLinearSolver ls) { return *static_cast<Content*>(ls->content); }

SUNLinearSolver_Type get_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID get_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int setup(SUNLinearSolver ls, SUNMatrix A) {
  Content& c = content(ls);
  const int n = c.n;
  const Eigen::Map<const Eigen::MatrixXd> Am(SUNDenseMatrix_Data(A), 2 * n, 2 * n);  // column-major
  const double c12 = Am(0, n);                                                          // -gamma
  // S = A22 - c A21
  c.S = Am.bottomRightCorner(n, n) - c12 * Am.bottomLeftCorner(n, n);
  c.lu.compute(c.S);
  return all_finite(c.S) && c.lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 0.0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int solve(SUNLinearSolver ls, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
  Content& c = content(ls);
  const int n = c.n;
  const Eigen::Map<const Eigen::MatrixXd> Am(SUNDenseMatrix_Data(A), 2 * n, 2 * n);
  const double c12 = Am(0, n);
  const Eigen::Map<const Eigen::VectorXd> bv(N_VGetArrayPointer(b), 2 * n);
  Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), 2 * n);
  // S x2 = b2 - A21 b1,  x1 = b1 - c x2   (x and b may be the same vector)
  c.rhs = bv.tail(n);
  c.rhs.noalias() -= Am.bottomLeftCorner(n, n) * bv.head(n);
  xv.head(n) = bv.head(n);
  xv.tail(n) = c.lu.solve(c.rhs);
  xv.head(n) -= c12 * xv.tail(n);
  return all_finite(xv) ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_REC;
}

int free_solver(SUNLinearSolver ls) {
  if (!ls) return SUNLS_SUCCESS;
  delete static_cast<Content*>(ls->content);
  ls->content = nullptr;
  SUNLinSolFreeEmpty(ls);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_block_linear_solver(int n, SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  if (!ls) return nullptr;
  ls->ops->gettype = get_type;
  ls->ops->getid = get_id;
  ls->ops->setup = setup;
  ls->ops->solve = solve;
  ls->ops->free = free_solver;
  ls->content = new Content(n);
  return ls;
}

}  // namespace softloop::sim
