// Replay mode c (`sasmc replay --mode residual`): the model residual of a log,
//   f̃_k = τ_k − (M(q_k) q̈_k + C(q_k, q̇_k) q̇_k + G(q_k) + F_f(q̇_k))            (1)
// with q̈ (and q̇ unless taken from the log) from the centred Savitzky–Golay differentiator. The
// quantiles of ‖f̃‖ are the h_f that assumption (3), ‖f̃‖ ≤ h_f, would need on this robot with this
// model. Per window of the log (and over the whole log), least squares for the estimated parameters,
//   y_k = τ_k − Y_R(k) β_R = Y_E(k) β_E + f̃_k,   Y = Model::Y(q, q̇, q̇, q̈)          (2)
// accumulated as A = Σ Y_Eᵀ Y_E, b = Σ Y_Eᵀ y (constant memory), with the condition number of the
// stacked regressor, cond(Y_E) = sqrt(λmax(A)/λmin(A)), raw and with unit-norm columns.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "sasmc/core/model.hpp"
#include "sasmc/hw_replay/quantiles.hpp"
#include "sasmc/hw_replay/state_stream.hpp"

namespace sasmc {

struct LsWindow {
  double t0 = 0.0, t1 = 0.0;
  long rows = 0;
  std::vector<double> beta_E;      // NaN where A is singular to working precision
  double cond = 0.0;               // cond(Y_E), stacked over the window
  double cond_scaled = 0.0;        // the same with unit-norm columns
  double rms_fit = 0.0;            // sqrt(Σ‖y − Y_E β̂_E‖² / (rows n)): what no β_E explains
  double rms_model = 0.0;          // sqrt(Σ‖f̃‖² / (rows n)) with the model's β
};

struct ResidualOptions {
  StateStreamOptions stream;
  double window = 1.0;  // LS window length [s]
  void validate() const {
    if (!(window > 0.0) || !std::isfinite(window))
      throw InputError("--window", format_value(window), "a window length in s, finite and > 0");
    stream.sg.validate();
  }
};

struct ResidualReport {
  StreamSummary stream;
  // ‖f̃‖ over the rows with a centred window: nearest-rank quantiles (0.1% relative) and the max.
  double p50 = 0, p90 = 0, p95 = 0, p99 = 0, p999 = 0, max = 0, t_max = 0;
  std::vector<double> max_abs, rms;  // per joint |f̃_i|
  std::vector<double> tau_rms;       // per joint, of the torque itself (for scale)
  std::vector<double> beta_E_model;  // the model's β_E
  std::vector<LsWindow> windows;
  LsWindow whole;
};

namespace detail {

template <int KE>
struct LsAccumulator {
  Mat<KE, KE> A = Mat<KE, KE>::Zero();
  Vec<KE> b = Vec<KE>::Zero();
  double yy = 0.0, ff = 0.0;
  long rows = 0;
  double t0 = 0.0, t1 = 0.0;

  template <int N>
  void add(double t, const Mat<N, KE>& Y_E, const Vec<N>& y, const Vec<N>& f_tilde) {
    if (rows == 0) t0 = t;
    t1 = t;
    A.noalias() += Y_E.transpose() * Y_E;
    b.noalias() += Y_E.transpose() * y;
    yy += y.squaredNorm();
    ff += f_tilde.squaredNorm();
    ++rows;
  }

  LsWindow solve(int n) const {
    LsWindow w;
    w.t0 = t0;
    w.t1 = t1;
    w.rows = rows;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double m = static_cast<double>(rows * n);
    w.rms_model = rows ? std::sqrt(ff / m) : nan;
    const Eigen::SelfAdjointEigenSolver<Mat<KE, KE>> es(A, Eigen::EigenvaluesOnly);
    const double lmax = es.eigenvalues().maxCoeff(), lmin = es.eigenvalues().minCoeff();
    w.cond = lmin > 0.0 ? std::sqrt(lmax / lmin) : std::numeric_limits<double>::infinity();
    Vec<KE> d;
    for (int j = 0; j < KE; ++j) d[j] = A(j, j) > 0.0 ? 1.0 / std::sqrt(A(j, j)) : 0.0;
    const Mat<KE, KE> As = d.asDiagonal() * A * d.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Mat<KE, KE>> ess(As, Eigen::EigenvaluesOnly);
    const double smax = ess.eigenvalues().maxCoeff(), smin = ess.eigenvalues().minCoeff();
    w.cond_scaled = smin > 0.0 ? std::sqrt(smax / smin) : std::numeric_limits<double>::infinity();
    w.beta_E.assign(KE, nan);
    if (rows > 0 && lmin > 1e-13 * lmax) {
      const Vec<KE> beta = A.ldlt().solve(b);
      for (int j = 0; j < KE; ++j) w.beta_E[static_cast<std::size_t>(j)] = beta[j];
      const double rss = std::max(0.0, yy - 2.0 * beta.dot(b) + beta.dot(A * beta));
      w.rms_fit = std::sqrt(rss / m);
    } else {
      w.rms_fit = nan;
    }
    return w;
  }
};

}  // namespace detail

// `out` (optional) receives per row: time, q̇ (n), q̈ (n), f̃ (n).
template <RobotModel Model>
ResidualReport model_residual(const std::string& path, const ColumnMap& map, const Model& model,
                              const ResidualOptions& o, LogWriter* out = nullptr) {
  o.validate();
  constexpr int n = Model::n, k = Model::k, kE = Model::kE;
  const Vec<k> beta = model.beta();
  Vec<kE> beta_E;
  for (int j = 0; j < kE; ++j) beta_E[j] = beta[Model::estimated[static_cast<std::size_t>(j)]];
  LogQuantiles norms(1e-12, 1e6);
  Vec<n> max_abs = Vec<n>::Zero(), sum_f2 = Vec<n>::Zero(), sum_tau2 = Vec<n>::Zero();
  detail::LsAccumulator<kE> whole, win;
  ResidualReport rep;
  double t_max = 0.0, window_end = 0.0;
  bool first = true;
  std::vector<double> row;
  rep.stream = stream_states<n>(path, map, o.stream, [&](double t, const Vec<n>& q, const Vec<n>& q_dot,
                                                         const Vec<n>& q_ddot, const StateRow<n>& r) {
    const Vec<n> model_tau = model.M(q) * q_ddot + model.C(q, q_dot) * q_dot + model.G(q) + model.F_f(q_dot);
    const Vec<n> f_tilde = r.tau - model_tau;  // (1)
    const double fn = f_tilde.norm();
    if (!(fn <= norms.max()) || norms.count() == 0) t_max = t;
    norms.add(fn);
    max_abs = max_abs.cwiseMax(f_tilde.cwiseAbs());
    sum_f2 += f_tilde.cwiseAbs2();
    sum_tau2 += r.tau.cwiseAbs2();
    // (2): y = τ − Y_R β_R; Y β = model_tau up to rounding, so Y_R β_R = Y β − Y_E β_E.
    const Mat<n, k> Y = Model::Y(q, q_dot, q_dot, q_ddot);
    const Mat<n, kE> Y_E = select_Y_E<Model>(Y);
    const Vec<n> y = r.tau - (Y * beta - Y_E * beta_E);
    if (first) {
      window_end = t + o.window;
      first = false;
    }
    if (t >= window_end) {
      rep.windows.push_back(win.solve(n));
      win = {};
      while (t >= window_end) window_end += o.window;
    }
    win.add(t, Y_E, y, f_tilde);
    whole.add(t, Y_E, y, f_tilde);
    if (out) {
      row.clear();
      for (int i = 0; i < n; ++i) row.push_back(q_dot[i]);
      for (int i = 0; i < n; ++i) row.push_back(q_ddot[i]);
      for (int i = 0; i < n; ++i) row.push_back(f_tilde[i]);
      out->row(t, row);
    }
  });
  if (win.rows > 0) rep.windows.push_back(win.solve(n));
  rep.whole = whole.solve(n);
  rep.p50 = norms.quantile(0.5);
  rep.p90 = norms.quantile(0.9);
  rep.p95 = norms.quantile(0.95);
  rep.p99 = norms.quantile(0.99);
  rep.p999 = norms.quantile(0.999);
  rep.max = norms.max();
  rep.t_max = t_max;
  const double m = static_cast<double>(rep.stream.fitted);
  for (int i = 0; i < n; ++i) {
    rep.max_abs.push_back(max_abs[i]);
    rep.rms.push_back(std::sqrt(sum_f2[i] / m));
    rep.tau_rms.push_back(std::sqrt(sum_tau2[i] / m));
  }
  rep.beta_E_model.assign(beta_E.data(), beta_E.data() + kE);
  return rep;
}

// The columns `out` of model_residual gets (after time).
inline std::vector<std::string> residual_columns(int n) {
  std::vector<std::string> c;
  for (const char* base : {"q_dot", "q_ddot", "f_tilde"})
    for (int i = 1; i <= n; ++i) c.push_back(base + std::to_string(i));
  return c;
}

}  // namespace sasmc
