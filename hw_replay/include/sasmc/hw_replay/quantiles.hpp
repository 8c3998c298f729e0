// Quantiles of a stream in constant memory: a Boost.Histogram over log-spaced bins (relative width
// `resolution`) between lo and hi, plus the exact count, min and max. quantile(p) is the
// nearest-rank quantile (the smallest value with at least ⌈pN⌉ samples at or below it) to within
// one bin, i.e. a relative error ≤ resolution; values below lo (zeros included) and above hi land
// in the under/overflow bins and report as the exact min / max. Used for timestamp jitter and for
// the model residual ‖f̃‖ (sasmc replay).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/histogram.hpp>

namespace sasmc {

class LogQuantiles {
 public:
  LogQuantiles(double lo, double hi, double resolution = 1e-3)
      : h_(boost::histogram::make_histogram(Axis(bins_for(lo, hi, resolution), lo, hi))) {}

  void add(double x) {
    h_(x);
    if (n_ == 0 || x < min_) min_ = x;
    if (n_ == 0 || x > max_) max_ = x;
    ++n_;
  }

  long count() const noexcept { return n_; }
  double min() const noexcept { return n_ ? min_ : std::numeric_limits<double>::quiet_NaN(); }
  double max() const noexcept { return n_ ? max_ : std::numeric_limits<double>::quiet_NaN(); }

  double quantile(double p) const {
    if (n_ == 0) return std::numeric_limits<double>::quiet_NaN();
    const double rank = std::max(1.0, std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(n_)));
    const int bins = h_.axis().size();
    double acc = 0.0;
    for (int i = -1; i <= bins; ++i) {
      acc += h_.at(i);
      if (acc >= rank) {
        if (i < 0) return min_;
        if (i >= bins) return max_;
        const auto b = h_.axis().bin(i);
        return std::clamp(std::sqrt(b.lower() * b.upper()), min_, max_);
      }
    }
    return max_;
  }

  // Samples in bins entirely above x (x's own bin excluded): the count of values > x to one bin.
  long count_above(double x) const {
    const int bins = h_.axis().size();
    const int from = h_.axis().index(x) + 1;
    double c = 0.0;
    for (int i = std::max(from, -1); i <= bins; ++i) c += h_.at(i);
    return static_cast<long>(c);
  }

 private:
  using Axis = boost::histogram::axis::regular<double, boost::histogram::axis::transform::log>;
  static unsigned bins_for(double lo, double hi, double resolution) {
    return static_cast<unsigned>(std::ceil(std::log(hi / lo) / std::log1p(resolution)));
  }
  decltype(boost::histogram::make_histogram(std::declval<Axis>())) h_;
  long n_ = 0;
  double min_ = 0.0, max_ = 0.0;
};

}  // namespace sasmc
