// A centered Savitzky–Golay smoothing differentiator on the log's own timestamps (replay mode
// c). At each sample k with m samples on either side, the least-squares polynomial of degree p
// through (t_j, q_j), j = k−m … k+m, is fitted in s = (t_j − t_k)/h, h = (t_{k+m} − t_{k−m})/2;
// q̂ = c_0, q̇ = c_1/h, q̈ = 2 c_2/h². On uniform timestamps this is the classical Savitzky–Golay
// filter (Savitzky & Golay 1964); on jittered ones it stays a least-squares fit at the true times
// instead of assuming a fixed step. The first and last m samples have no centered window and give
// no output. Streaming: a ring of 2m+1 samples, each with a payload carried to its output.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

struct SgOptions {
  int half_width = 25;  // m: samples on each side (±50 ms at the DFKI logs' 500 Hz; shorter windows are noise-dominated there)
  int degree = 3;       // p
  static constexpr int max_degree = 6;
  void validate() const {
    if (half_width < 1 || half_width > 500)
      throw InputError("--sg-half-width", std::to_string(half_width), "an integer in [1, 500] (samples each side)");
    if (degree < 2 || degree > max_degree || degree > 2 * half_width)
      throw InputError("--sg-degree", std::to_string(degree),
                       "an integer in [2, " + std::to_string(max_degree) + "] and at most 2 x half-width (q̈ needs 2)");
  }
};

template <int N, typename Payload>
class SgDifferentiator {
 public:
  struct Output {
    double t;
    Vec<N> q, q_dot, q_ddot;  // smoothed position and its derivatives at t
    Payload payload;          // what was pushed with the centre sample
  };

  explicit SgDifferentiator(const SgOptions& o) : o_(o), size_(2 * o.half_width + 1), ring_(static_cast<std::size_t>(size_)) {
    o_.validate();
  }

  // Push the next sample; once 2m+1 are in, returns the fit at the sample m back.
  std::optional<Output> push(double t, const Vec<N>& q, const Payload& payload) {
    ring_[static_cast<std::size_t>(head_)] = {t, q, payload};
    head_ = (head_ + 1) % size_;
    if (count_ < size_) ++count_;
    if (count_ < size_) return std::nullopt;
    return fit();
  }

 private:
  struct Sample {
    double t = 0.0;
    Vec<N> q = Vec<N>::Zero();
    Payload payload{};
  };
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, SgOptions::max_degree + 1, SgOptions::max_degree + 1>;
  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, N, 0, SgOptions::max_degree + 1, N>;

  const Sample& at(int j) const { return ring_[static_cast<std::size_t>((head_ + j) % size_)]; }  // j = 0 oldest

  Output fit() const {
    const int m = o_.half_width, p = o_.degree;
    const Sample& c = at(m);
    const double h = 0.5 * (at(size_ - 1).t - at(0).t);
    Gram A = Gram::Zero(p + 1, p + 1);
    Rhs b = Rhs::Zero(p + 1, N);
    double pw[SgOptions::max_degree * 2 + 1];
    for (int j = 0; j < size_; ++j) {
      const Sample& s = at(j);
      const double x = (s.t - c.t) / h;
      pw[0] = 1.0;
      for (int e = 1; e <= 2 * p; ++e) pw[e] = pw[e - 1] * x;
      for (int r = 0; r <= p; ++r) {
        for (int col = 0; col <= p; ++col) A(r, col) += pw[r + col];
        b.row(r) += pw[r] * s.q.transpose();
      }
    }
    const Rhs coef = A.ldlt().solve(b);
    Output o{c.t, coef.row(0).transpose(), coef.row(1).transpose() / h, 2.0 * coef.row(2).transpose() / (h * h), c.payload};
    return o;
  }

  SgOptions o_;
  int size_;
  std::vector<Sample> ring_;
  int head_ = 0, count_ = 0;
};

}  // namespace sasmc
