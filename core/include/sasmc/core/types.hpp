// Fixed-size Eigen aliases used by every kernel. Sizes are compile-time so a control step never
// allocates (DESIGN.md, core/).
#pragma once

#include <Eigen/Dense>

namespace sasmc {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;
template <int R, int C>
using Mat = Eigen::Matrix<double, R, C>;

}  // namespace sasmc
