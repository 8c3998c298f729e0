#include "sasmc/scenarios/dfki_params.hpp"

#include <cmath>
#include <map>
#include <set>

#include <yaml-cpp/yaml.h>

#include "sasmc/core/errors.hpp"

namespace sasmc {

DfkiPhysical load_dfki_parameters(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, "(unreadable)", "a readable model_parameters.yml");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1), "(YAML syntax)", e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "(not a mapping)", "key: value lines (model_parameters.yml)");
  DfkiPhysical p;
  const std::map<std::string, double*> fields = {
      {"I1", &p.I1}, {"I2", &p.I2}, {"Ir", &p.Ir}, {"b1", &p.b1}, {"b2", &p.b2}, {"cf1", &p.cf1},
      {"cf2", &p.cf2}, {"g", &p.g}, {"gr", &p.gr}, {"l1", &p.l1}, {"l2", &p.l2}, {"m1", &p.m1},
      {"m2", &p.m2}, {"r1", &p.r1}, {"r2", &p.r2}, {"tl1", &p.tl1}, {"tl2", &p.tl2}};
  std::set<std::string> seen;
  for (const auto& kv : root) {
    // A key that is not a scalar (a sequence or a mapping as a key) has no name to convert.
    if (!kv.first.IsScalar())
      throw InputError(path + ":" + std::to_string(kv.first.Mark().line + 1), "(a key that is not a name)", "key: value lines (model_parameters.yml)");
    const std::string key = kv.first.Scalar();
    const std::string where = path + ":" + std::to_string(kv.first.Mark().line + 1) + ": " + key;
    auto it = fields.find(key);
    if (it == fields.end()) {
      std::string all;
      for (const auto& [k, v] : fields) all += (all.empty() ? "" : ", ") + k;
      throw InputError(where, "(unknown key)", "one of " + all);
    }
    if (!seen.insert(key).second) throw InputError(where, "(duplicate)", "each key once");
    double v = 0.0;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where, kv.second.IsScalar() ? kv.second.Scalar() : "(not a scalar)", "a number");
    }
    if (!std::isfinite(v)) throw InputError(where, format_value(v), "a finite number");
    const bool nonneg = key != "g";  // every parameter is a mass, length, inertia, ratio or bound
    if (nonneg && v < 0.0) throw InputError(where, format_value(v), "a number >= 0");
    *it->second = v;
  }
  for (const auto& [k, v] : fields)
    if (!seen.count(k)) throw InputError(path + ": " + k, "(missing)", "every key of model_parameters.yml");
  return p;
}

}  // namespace sasmc
