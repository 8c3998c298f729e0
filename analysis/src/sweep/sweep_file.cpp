// Sweep files (sweep.hpp): the number readers and the file's text, the limits and failure
// conditions on a sample's rows, and the sweep's hash. The parser is in sweep_parse.cpp and
// sweep_parameters.cpp, the design in sweep_design.cpp, a sample's set-up in sweep_setup.cpp
// (sweep_file_internal.hpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "sweep_file_internal.hpp"
#include "sasmc/analysis/run/reproduce.hpp"
#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/sweep/sweep.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

const std::vector<std::string>& sweep_parameter_names() {
  static const std::vector<std::string> names = {"payload", "m_p_hat0", "h_f", "rho", "noise_std",
                                                 "omega_f", "zeta_f", "friction_scale", "velocity_cutoff_hz"};
  return names;
}

namespace sweep_file {

double number(const Located& L, const toml::node& n, const std::string& key) {
  if (const auto v = toml_read::as_number(n)) return *v;
  throw L.error(line_of(n), key, show(n), "a number");
}

std::optional<double> opt_number(const Located& L, const toml::table& t, const std::string& where, const char* k) {
  if (auto n = t.get(k)) return number(L, *n, where + k);
  return std::nullopt;
}

}  // namespace sweep_file

namespace {

std::string read_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(path, "(not a regular file)", "a sweep file");
  if (std::filesystem::exists(st) && std::filesystem::file_size(path, ec) > sweep_file::kMaxScenarioBytes)
    throw InputError(path, std::to_string(std::filesystem::file_size(path, ec)) + " bytes", "a sweep file of at most 16 MiB");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "(file)", "a readable sweep file (cannot open)");
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

}  // namespace

Sweep load_sweep(const std::string& path) { return parse_sweep(read_file(path), path); }

std::string limits_exceeded(const Sweep& s, const std::vector<std::pair<std::string, double>>& metrics) {
  std::string out;
  for (const auto& l : s.limits)
    for (const auto& [k, v] : metrics)
      if (k == l.metric && std::isfinite(v) && v > l.above)
        out += (out.empty() ? "" : "; ") + k + " = " + format_value(v) + " > " + format_value(l.above) + " (limits." + l.key + ")";
  return out;
}

bool failure_on_parameters_only(const Sweep& s) {
  return !s.failures.empty() && std::all_of(s.failures.begin(), s.failures.end(), [](const Sweep::Failure& f) {
           return f.kind == Sweep::Failure::Kind::parameter;
         });
}

namespace {
// 1 + (v − above) / |above| (1 exactly at the threshold; |above| = 1 for a threshold of 0).
double relative_to(double v, double above) { return 1.0 + (v - above) / (above != 0.0 ? std::abs(above) : 1.0); }
}  // namespace

double failure_performance(const Sweep& s, const std::vector<double>& values, const std::vector<ResultRow>& rows) {
  if (s.failures.empty())
    throw InputError(s.path, "(no failure defined)", "[[failure]] tables or [limits] saying what a failed sample is");
  const double inf = std::numeric_limits<double>::infinity();
  double combined = s.failure_all ? inf : -inf;
  for (const auto& f : s.failures) {
    double y = -inf;
    if (f.kind == Sweep::Failure::Kind::parameter) {
      y = relative_to(values[static_cast<std::size_t>(f.parameter)], f.above);
    } else {
      for (const auto& r : rows) {
        if (!f.controller.empty() && r.controller != f.controller) continue;
        double yr = 0.0;
        switch (f.kind) {
          case Sweep::Failure::Kind::index: {
            if (r.status != "ok" && r.status != "failed_limit") { yr = inf; break; }  // no indices to bound
            const auto m = std::find_if(r.metrics.begin(), r.metrics.end(), [&](const auto& p) { return p.first == f.metric; });
            yr = m == r.metrics.end() || std::isnan(m->second) ? inf : relative_to(m->second, f.above);
            break;
          }
          case Sweep::Failure::Kind::status: yr = r.status == f.status ? 1.0 : 0.0; break;
          case Sweep::Failure::Kind::check: {
            double verdict = std::numeric_limits<double>::quiet_NaN(), margin = verdict;
            for (const auto& [k, v] : r.metrics) {
              if (k == "check." + f.check + ".verdict") verdict = v;
              if (k == "check." + f.check + ".margin") margin = v;
            }
            if (verdict == 1.0) yr = 1.0 + std::tanh(std::isnan(margin) ? 1.0 : std::max(0.0, -margin));
            else yr = std::min(1.0 - 1e-12, std::isnan(margin) ? 0.0 : 1.0 - std::tanh(std::max(0.0, margin)));
            break;
          }
          case Sweep::Failure::Kind::parameter: break;
        }
        y = std::max(y, yr);
      }
    }
    combined = s.failure_all ? std::min(combined, y) : std::max(combined, y);
  }
  return combined;
}

std::string sweep_hash(const Sweep& s) { return digest_hex(s.text + std::string("\0base scenario\0", 15) + s.base_text); }

}  // namespace sasmc
