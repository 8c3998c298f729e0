// RapidCheck generators for the tests. Reals are drawn on a fine integer lattice so that
// shrinking moves toward the nominal value (the first argument), not toward 0.
#pragma once

#include <rapidcheck.h>

#include "sasmc/core/types.hpp"

namespace sasmc::testing {

// A real in [lo, hi]; shrinks toward `nominal` (clamped into the range).
inline rc::Gen<double> real_in(double lo, double hi, double nominal) {
  constexpr int steps = 1 << 20;
  const double nom = std::min(std::max(nominal, lo), hi);
  return rc::gen::map(rc::gen::inRange(-steps, steps + 1), [=](int i) {
    // i = 0 ↦ nominal; positive ↦ toward hi, negative ↦ toward lo.
    return i >= 0 ? nom + (hi - nom) * (static_cast<double>(i) / steps)
                  : nom + (nom - lo) * (static_cast<double>(i) / steps);
  });
}
inline rc::Gen<double> real_in(double lo, double hi) { return real_in(lo, hi, 0.5 * (lo + hi)); }

template <int N>
rc::Gen<Vec<N>> vec_in(double lo, double hi, double nominal = 0.0) {
  return rc::gen::map(rc::gen::container<std::vector<double>>(N, real_in(lo, hi, nominal)), [](const std::vector<double>& v) {
    Vec<N> x;
    for (int i = 0; i < N; ++i) x[i] = v[static_cast<std::size_t>(i)];
    return x;
  });
}

}  // namespace sasmc::testing
