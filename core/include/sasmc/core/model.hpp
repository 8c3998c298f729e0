// The robot-model concept. A model is an immutable value (DESIGN.md): the true parameters of one
// robot instance, the matrices of eq. (1) and the regressor of Property 3, eq. (2). Kernels are
// templates over a type satisfying RobotModel, so another arm is a new model, not new controller
// code.
#pragma once

#include <array>
#include <concepts>

#include "sasmc/core/types.hpp"

namespace sasmc {

template <typename T>
concept RobotModel = requires(const T& m, const Vec<T::n>& v) {
  requires T::n >= 1;
  requires T::k >= 1;
  requires T::kE >= 1 && T::kE <= T::k;
  { T::estimated } -> std::convertible_to<std::array<int, T::kE>>;  // indices of β_E in β
  { m.M(v) } -> std::convertible_to<Mat<T::n, T::n>>;               // inertia, Property 1
  { m.C(v, v) } -> std::convertible_to<Mat<T::n, T::n>>;            // Coriolis/centrifugal
  { m.G(v) } -> std::convertible_to<Vec<T::n>>;                     // gravity
  { m.F_f(v) } -> std::convertible_to<Vec<T::n>>;                   // modelled friction
  { T::Y(v, v, v, v) } -> std::convertible_to<Mat<T::n, T::k>>;     // regressor (2)
  { m.beta() } -> std::convertible_to<Vec<T::k>>;                   // true β of this instance
};

// Y_E: the columns of Y that multiply the estimated parameters β_E.
template <RobotModel Model>
Mat<Model::n, Model::kE> select_Y_E(const Mat<Model::n, Model::k>& Y) noexcept {
  Mat<Model::n, Model::kE> Y_E;
  for (int j = 0; j < Model::kE; ++j) Y_E.col(j) = Y.col(Model::estimated[static_cast<std::size_t>(j)]);
  return Y_E;
}

}  // namespace sasmc
