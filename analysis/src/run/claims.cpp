#include "sasmc/analysis/run/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sasmc/core/errors.hpp"

namespace sasmc {
namespace {

const ScaraIndices& get(const CaseResults& r, const std::string& name) {
  auto it = r.find(name);
  if (it == r.end()) throw InputError("case", "\"" + name + "\"", "present in the results (claims need all seven cases)");
  return it->second;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4e", v);
  return b;
}

// Record "a < b" (strict) with its numbers; NaN never passes.
void less(ClaimResult& c, const std::string& what, double a, double b) {
  const bool ok = a < b;
  c.pass = c.pass && ok;
  c.details.push_back(std::string(ok ? "  ok   " : "  FAIL ") + what + ": " + fmt(a) + " < " + fmt(b));
}

void leq(ClaimResult& c, const std::string& what, double a, double b) {
  const bool ok = a <= b;
  c.pass = c.pass && ok;
  c.details.push_back(std::string(ok ? "  ok   " : "  FAIL ") + what + ": " + fmt(a) + " <= " + fmt(b));
}

// "A beats B" on transient (e^M) and final error (e^F, L[e_f]), each joint.
void beats(ClaimResult& c, const CaseResults& r, const std::string& a, const std::string& b) {
  const auto& A = get(r, a);
  const auto& B = get(r, b);
  for (int i = 0; i < 2; ++i) {
    const std::string j = std::to_string(i + 1);
    less(c, "e" + j + "^M  " + a + " vs " + b, A.eM[i], B.eM[i]);
    less(c, "e" + j + "^F  " + a + " vs " + b, A.eF[i], B.eF[i]);
    less(c, "L[e" + j + "f] " + a + " vs " + b, A.Lef[i], B.Lef[i]);
  }
}

}  // namespace

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
std::vector<ClaimResult> check_paper_claims(const CaseResults& r, double true_payload, const ClaimThresholds& th) {
  const std::vector<std::string> adaptive = {"SASMC I", "SASMC II", "AC(i)", "AC(ii)"};
  const std::vector<std::string> ssmc = {"SSMC I(i)", "SSMC I(ii)", "SSMC II"};
  std::vector<ClaimResult> out;

  ClaimResult c1{1, "adaptive controllers reach almost zero final error and m̂_p converges to the true value", true, {}};
  for (int i = 0; i < 2; ++i) {
    double best_ssmc = INFINITY;
    for (const auto& s : ssmc) best_ssmc = std::min(best_ssmc, get(r, s).eF[i]);
    for (const auto& a : adaptive)
      leq(c1, "e" + std::to_string(i + 1) + "^F " + a + " vs " + fmt(th.final_error_ratio) + " x min SSMC",
          get(r, a).eF[i], th.final_error_ratio * best_ssmc);
  }
  for (const auto& a : adaptive)
    leq(c1, "|m̂_p(T_f) - m_p| " + a, std::abs(get(r, a).beta_hat_E_final[0] - true_payload), th.estimate_tolerance);
  out.push_back(c1);

  ClaimResult c2{2, "SASMC I and II beat SSMC I and II on final error (e^F, L[e_f]) and transient (e^M)", true, {}};
  beats(c2, r, "SASMC I", "SSMC I(i)");
  beats(c2, r, "SASMC I", "SSMC I(ii)");
  beats(c2, r, "SASMC II", "SSMC II");
  out.push_back(c2);

  ClaimResult c3{3, "SASMC II / SSMC II beat SASMC I / SSMC I on transient and final error", true, {}};
  beats(c3, r, "SASMC II", "SASMC I");
  beats(c3, r, "SSMC II", "SSMC I(i)");
  beats(c3, r, "SSMC II", "SSMC I(ii)");
  out.push_back(c3);

  ClaimResult c4{4, "SSMC I(ii) chatters (largest L[du_2]); all others use about the same effort L[u]", true, {}};
  const auto& chat = get(r, "SSMC I(ii)");
  std::vector<std::string> others;
  for (const auto& [name, idx] : r)
    if (name != "SSMC I(ii)") others.push_back(name);
  for (const auto& o : others) less(c4, "L[du_2] " + o + " vs SSMC I(ii)", get(r, o).Ldu[1], chat.Ldu[1]);
  for (int i = 0; i < 2; ++i) {
    std::vector<double> lu;
    for (const auto& o : others) lu.push_back(get(r, o).Lu[i]);
    std::sort(lu.begin(), lu.end());
    const std::size_t m = lu.size();
    const double med = (m % 2) ? lu[m / 2] : 0.5 * (lu[m / 2 - 1] + lu[m / 2]);
    for (const auto& o : others) {
      const double dev = std::abs(get(r, o).Lu[i] - med) / med;
      leq(c4, "|L[u_" + std::to_string(i + 1) + "] - median|/median " + o, dev, th.effort_band);
    }
  }
  out.push_back(c4);
  return out;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

ClaimResult check_claim5(const CaseResults& ex, double true_payload, const CaseResults& sim_ex,
                         const CaseResults& sim_ideal, const ClaimThresholds& th) {
  ClaimResult c{5, "experiment plant: SASMC L[e_f] < half of SSMC; AC estimate drifts; simulation gains chatter or diverge",
                true, {}};
  for (const auto& [a, b] : {std::pair<std::string, std::string>{"SASMC I", "SSMC I"}, {"SASMC II", "SSMC II"}})
    for (int i = 0; i < 2; ++i)
      less(c, "L[e" + std::to_string(i + 1) + "f] " + a + " vs " + fmt(th.experiment_final_ratio) + " x " + b,
           get(ex, a).Lef[i], th.experiment_final_ratio * get(ex, b).Lef[i]);
  for (const auto& a : {"AC(i)", "AC(ii)"}) {
    const double drift = std::abs(get(ex, a).beta_hat_E_final[0] - true_payload);
    const bool ok = drift > th.drift_threshold;
    c.pass = c.pass && ok;
    c.details.push_back(std::string(ok ? "  ok   " : "  FAIL ") + "|m̂_p(T_f) - m_p| " + a + ": " + fmt(drift) + " > " +
                        fmt(th.drift_threshold));
  }
  for (const auto& [name, idx] : sim_ex) {
    if (std::isnan(idx.L2_e)) {
      c.details.push_back("  ok   " + name + ": diverged on the experiment plant");
      continue;
    }
    const auto& ideal = get(sim_ideal, name);
    const double lhs = idx.Ldu.maxCoeff(), rhs = th.chatter_factor * ideal.Ldu.maxCoeff();
    const bool ok = lhs >= rhs;
    c.pass = c.pass && ok;
    c.details.push_back(std::string(ok ? "  ok   " : "  FAIL ") + "max L[du] " + name + " experiment plant vs " +
                        fmt(th.chatter_factor) + " x ideal plant: " + fmt(lhs) + " >= " + fmt(rhs));
  }
  return c;
}

}  // namespace sasmc
