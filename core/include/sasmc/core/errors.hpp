// Error types. Bad user input throws InputError naming the field, the offending value and what
// is allowed; these checks are always on (also in Release, DESIGN.md house style 6).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace sasmc {

// A parameter, option or file field that is not acceptable.
class InputError : public std::invalid_argument {
 public:
  InputError(const std::string& field, const std::string& value, const std::string& expected);
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expected() const noexcept { return expected_; }

 private:
  std::string field_, value_, expected_;
};

// Format a scalar or Eigen matrix for an error message (full precision, rows in brackets).
std::string format_value(double v);
template <typename Derived>
std::string format_value(const Eigen::MatrixBase<Derived>& m) {
  std::ostringstream os;
  os.precision(17);
  os << '[';
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (m.cols() > 1) os << '[';
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      os << m(r, c);
      if (c + 1 < m.cols()) os << ", ";
    }
    if (m.cols() > 1) os << ']';
    if (r + 1 < m.rows()) os << ", ";
  }
  os << ']';
  return os.str();
}

// Always-on checks used by parameter validation.
void require_positive(const std::string& field, double v);      // v > 0, finite
void require_nonnegative(const std::string& field, double v);   // v >= 0, finite
void require_finite(const std::string& field, double v);

// Symmetric positive definite: finite, |A - Aᵀ| <= 1e-12 |A|, Cholesky succeeds with
// strictly positive smallest eigenvalue.
template <typename Derived>
void require_spd(const std::string& field, const Eigen::MatrixBase<Derived>& A) {
  using M = typename Derived::PlainObject;
  const M a = A;
  if (!a.allFinite()) throw InputError(field, format_value(a), "a finite symmetric positive definite matrix");
  const double asym = (a - a.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * (1.0 + a.cwiseAbs().maxCoeff()))
    throw InputError(field, format_value(a), "a symmetric matrix (A = Aᵀ) that is positive definite");
  Eigen::SelfAdjointEigenSolver<M> es(a, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success || !(es.eigenvalues().minCoeff() > 0.0))
    throw InputError(field, format_value(a), "a positive definite matrix (all eigenvalues > 0)");
}

}  // namespace sasmc
