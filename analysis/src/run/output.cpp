#include "sasmc/analysis/run/output.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "sasmc/analysis/run/json_file.hpp"

#include "sasmc/core/atomic_file.hpp"
#include "sasmc/core/errors.hpp"

namespace sasmc {

void print_index_table(std::ostream& out, const std::vector<NamedRun>& runs) {
  char line[512];
  std::snprintf(line, sizeof line, "%-11s %-8s %10s %10s %10s %10s %10s %10s %10s %10s %10s %10s %10s %11s %10s\n",
                "case", "status", "L2[e]", "e1^M", "e2^M", "e1^F", "e2^F", "L[e1f]", "L[e2f]", "L[u1]", "L[u2]",
                "L[du1]", "L[du2]", "m_p_hat(Tf)", "max|xi|");
  out << line;
  for (const auto& [name, r] : runs) {
    const auto& x = r.indices;
    std::snprintf(line, sizeof line,
                  "%-11s %-8s %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %10.3e %11.4e %10.3e\n",
                  name.c_str(), to_string(r.status), x.L2_e, x.eM[0], x.eM[1], x.eF[0], x.eF[1], x.Lef[0], x.Lef[1],
                  x.Lu[0], x.Lu[1], x.Ldu[0], x.Ldu[1], x.beta_hat_E_final[0], x.xi_max);
    out << line;
  }
}

void write_json(const std::string& path, const std::vector<NamedRun>& runs) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  auto pair = [&](const Vec<2>& a) { return json::array({num(a[0]), num(a[1])}); };
  json j = json::object();
  for (const auto& [name, r] : runs) {
    const auto& x = r.indices;
    j[name] = {{"L2_e", num(x.L2_e)}, {"eM", pair(x.eM)},   {"eF", pair(x.eF)},
               {"Lef", pair(x.Lef)},  {"Lu", pair(x.Lu)},   {"Ldu", pair(x.Ldu)},
               {"mp_hat_final", num(x.beta_hat_E_final[0])}, {"xi_max", num(x.xi_max)}};
  }
  write_json_file(path, j);
}

void write_json_file(const std::string& path, const nlohmann::json& j, const std::string& option) {
  write_file_atomic(path, j.dump(2) + "\n", option);
}

void write_csv_dir(const std::string& dir, const std::vector<NamedRun>& runs) {
  std::vector<std::string> names;
  for (const auto& r : runs) names.push_back(r.first);
  const std::vector<std::string> stems = file_stems(names, "--csv: controller names");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--csv", "\"" + dir + "\"", "a directory that can be created (" + ec.message() + ")");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i].second;
    const std::string path = (std::filesystem::path(dir) / (stems[i] + ".csv")).string();
    AtomicFile f(path, "--csv");
    std::FILE* out = f.stream();
    std::fputs("t,q1,q2,q_d1,q_d2,e1,e2,xi1,xi2,tau1,tau2,tau_cmd1,tau_cmd2,mp_hat\n", out);
    for (const auto& s : r.series)
      std::fprintf(out, "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                   s.t, s.q[0], s.q[1], s.q_d[0], s.q_d[1], s.e[0], s.e[1], s.xi[0], s.xi[1], s.u[0], s.u[1],
                   s.tau_cmd[0], s.tau_cmd[1], s.beta_hat_E[0]);
    f.commit();
  }
}

}  // namespace sasmc
