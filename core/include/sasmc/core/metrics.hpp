// Performance indices of section 6-2, from the samples k = 0..N at t_k = k ΔT, integrals by the
// right-endpoint rectangle rule (PAPER_NOTES, conventions):
//   L2[e]    = sqrt((1/T_f) Σ_{k=1}^{N} ‖e_k‖² ΔT)
//   e_i^M    = max_{k=0..N} |e_i,k|
//   e_i^F    = max_{k=N−W..N} |e_i,k|              (W = 3 s / ΔT, t = T_f − 3 included)
//   L[e_if]  = (1/3) Σ_{k=N−W+1}^{N} |e_i,k| ΔT
//   L[u_i]   = (1/T_f) Σ_{k=1}^{N} |u_i,k| ΔT
//   L[Δu_i]  = (1/N) Σ_{k=1}^{N} |u_i,k − u_i,k−1|
// u_k is the torque applied on [t_k, t_{k+1}); max‖ξ‖ over the sampled ξ_k; β̂_E at t_N.
// Accumulated while the loop runs: no time series is needed.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/types.hpp"

namespace sasmc {

template <int N, int KE>
struct Indices {
  double L2_e = 0.0;
  Vec<N> eM = Vec<N>::Zero();
  Vec<N> eF = Vec<N>::Zero();
  Vec<N> Lef = Vec<N>::Zero();
  Vec<N> Lu = Vec<N>::Zero();
  Vec<N> Ldu = Vec<N>::Zero();
  Vec<KE> beta_hat_E_final = Vec<KE>::Zero();
  double xi_max = 0.0;

  static Indices nan() {
    const double q = std::numeric_limits<double>::quiet_NaN();
    Indices x;
    x.L2_e = q; x.eM.setConstant(q); x.eF.setConstant(q); x.Lef.setConstant(q);
    x.Lu.setConstant(q); x.Ldu.setConstant(q); x.beta_hat_E_final.setConstant(q); x.xi_max = q;
    return x;
  }
};

template <int N, int KE>
class IndexAccumulator {
 public:
  // samples N = T_f/ΔT; final window of final_window seconds (3 s in the paper).
  IndexAccumulator(long n_samples, double dt, double final_window = 3.0)
      : N_(n_samples), dt_(dt), T_f_(static_cast<double>(n_samples) * dt) {
    if (n_samples < 1) throw InputError("number of samples N", std::to_string(n_samples), "N >= 1");
    require_positive("dt", dt);
    require_positive("final window", final_window);
    W_ = std::lround(final_window / dt);
    if (W_ > N_) throw InputError("final window", format_value(final_window), "a window no longer than T_f");
    window_ = final_window;
  }

  void add(long k, const Vec<N>& e, const Vec<N>& xi, const Vec<N>& u) noexcept {
    const Vec<N> ae = e.cwiseAbs();
    acc_.eM = acc_.eM.cwiseMax(ae);
    acc_.xi_max = std::max(acc_.xi_max, xi.norm());
    if (k >= N_ - W_) acc_.eF = acc_.eF.cwiseMax(ae);
    if (k >= 1) {
      sum_e2_ += e.squaredNorm();
      if (k > N_ - W_) acc_.Lef += ae;
      acc_.Lu += u.cwiseAbs();
      acc_.Ldu += (u - u_prev_).cwiseAbs();
    }
    u_prev_ = u;
  }

  Indices<N, KE> finish(const Vec<KE>& beta_hat_E_final) const noexcept {
    Indices<N, KE> r = acc_;
    r.L2_e = std::sqrt(sum_e2_ * dt_ / T_f_);
    r.Lef = acc_.Lef * (dt_ / window_);
    r.Lu = acc_.Lu * (dt_ / T_f_);
    r.Ldu = acc_.Ldu / static_cast<double>(N_);
    r.beta_hat_E_final = beta_hat_E_final;
    return r;
  }

 private:
  long N_;
  long W_ = 0;
  double dt_, T_f_, window_ = 3.0;
  double sum_e2_ = 0.0;
  Vec<N> u_prev_ = Vec<N>::Zero();
  Indices<N, KE> acc_;
};

}  // namespace sasmc
