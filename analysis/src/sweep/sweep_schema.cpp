// The keys of a sweep file (sweep_schema.hpp). scenarios/README.md "Sweep files" explains them at
// length; a key added here is accepted by the parser and listed by `sasmc help sweep-file`.
#include "sasmc/analysis/sweep/sweep_schema.hpp"

#include <sstream>

namespace sasmc {

const std::vector<SweepFileKey>& sweep_file_schema() {
  static const std::vector<SweepFileKey> keys = {
      {"", "sweep", "table", "required", "the sweep: its name, base scenario, samples, design, seed and controllers"},
      {"", "parameter", "array of tables", "none (every sample is the base)", "what varies, one [[parameter]] per key"},
      {"", "failure", "array of tables", "none", "what a failed sample is, for `sasmc estimate` (and [limits])"},
      {"", "limits", "table", "none", "index = limit: a run above a limit is stored as failed_limit"},
      {"sweep", "name", "string", "required", "non-empty, no control characters; names the store's rows and the report"},
      {"sweep", "base", "string", "required", "the scenario file every sample starts from, relative to the sweep file"},
      {"sweep", "samples", "integer", "required (not with design = \"grid\")", "1 ... 1e8"},
      {"sweep", "design", "string", "\"random\"", "\"random\", \"lhs\", \"sobol\" or \"grid\""},
      {"sweep", "seed", "integer", "0", ">= 0; sample i draws every random number from (seed, i, stream)"},
      {"sweep", "controllers", "array of strings", "every controller of the base", "controller names of the base, each once"},
      {"sweep", "checks", "\"all\" or array of strings", "none", "theorem checks on every sample (sasmc check --all lists them)"},
      {"sweep", "failure", "string", "\"any\"", "\"any\" or \"all\": how the [[failure]] tables combine"},
      {"parameter", "name", "string", "required",
       "an alias (payload, m_p_hat0, h_f, rho, noise_std, omega_f, zeta_f, friction_scale, velocity_cutoff_hz) or a "
       "key path of the base (simulation.dt, friction.F_c[1], controller.\"SASMC II\".phi, controller.*.K_xi[0])"},
      {"parameter", "distribution", "string", "required unless same_as",
       "fixed, uniform, normal, truncated_normal, log_uniform, choice, grid, integer_uniform"},
      {"parameter", "value", "number", "required by fixed", "the fixed value"},
      {"parameter", "low", "number", "required by uniform, log_uniform, truncated_normal, integer_uniform", "lower end"},
      {"parameter", "high", "number", "required by uniform, log_uniform, truncated_normal, integer_uniform", "upper end"},
      {"parameter", "mean", "number", "required by normal, truncated_normal", "mean"},
      {"parameter", "sd", "number", "required by normal, truncated_normal", "standard deviation, > 0"},
      {"parameter", "values", "array of numbers", "required by choice, grid", "the values (integers for an integer key)"},
      {"parameter", "same_as", "string", "none", "the name of another parameter: this one takes its value"},
      {"failure", "index", "string", "one of index, status, check, parameter", "an index of a run (eF[2], L2_e, ...), with above"},
      {"failure", "above", "number", "required by index and parameter", "the threshold"},
      {"failure", "status", "string", "one of index, status, check, parameter", "\"diverged\" or \"failed\""},
      {"failure", "check", "string", "one of index, status, check, parameter", "a check of sweep.checks, violated"},
      {"failure", "parameter", "string", "one of index, status, check, parameter", "a parameter of the sweep, with above"},
      {"failure", "controller", "string", "any controller", "limit a run condition to one controller"},
      {"limits", "INDEX", "number", "none", "any index name (\"eM[1]\" quoted, xi_max bare): its largest allowed value"},
  };
  return keys;
}

std::set<std::string> sweep_file_keys(const std::string& table) {
  std::set<std::string> out;
  for (const auto& k : sweep_file_schema())
    if (k.table == table) out.insert(k.key);
  return out;
}

std::string sweep_file_help() {
  std::ostringstream o;
  o << "A sweep file (TOML): a [sweep] table, [[parameter]] tables, and for `sasmc estimate` [[failure]]\n"
       "tables and a [limits] table. examples/first-sweep.toml uses every key; scenarios/README.md\n"
       "(\"Sweep files\") explains them.\n";
  const std::pair<const char*, const char*> tables[] = {
      {"", "The file's tables"}, {"sweep", "[sweep]"}, {"parameter", "[[parameter]]"}, {"failure", "[[failure]]"}, {"limits", "[limits]"}};
  for (const auto& [t, title] : tables) {
    o << "\n" << title << "\n";
    for (const auto& k : sweep_file_schema())
      if (k.table == t)
        o << "  " << k.key << " (" << k.type << "; "
          << (k.default_value.rfind("required", 0) == 0 || k.default_value.rfind("one of", 0) == 0 ? k.default_value
                                                                                                    : "default: " + k.default_value)
          << ")\n      " << k.meaning << "\n";
  }
  return o.str();
}

}  // namespace sasmc
