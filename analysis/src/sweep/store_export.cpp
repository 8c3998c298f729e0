// The results store's exports (store.hpp): CSV (RFC 4180) and JSON, and the sweep digest.
#include "store_impl.hpp"

#include "sasmc/core/atomic_file.hpp"

namespace sasmc {

namespace {

std::string format_number(double v) {
  if (std::isnan(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// RFC 4180: a field with a comma, a double quote or a line break is quoted, quotes doubled.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// "-" is standard output (`export --csv -`).
void write_file(const std::string& path, const std::string& what, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    if (!std::cout) throw InputError(what, "\"-\" (standard output)", "a standard output that can be written");
    return;
  }
  write_file_atomic(path, text, what);
}

}  // namespace

namespace {

// The sample row of a result (both sorted by sample).
const SampleRow* find_sample(const std::vector<SampleRow>& samples, long idx) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), idx,
                                   [](const SampleRow& r, long i) { return r.index < i; });
  return it != samples.end() && it->index == idx ? &*it : nullptr;
}

}  // namespace

// GCC 12 false positive, GCC bug 105651: -Wrestrict on the memcpy of libstdc++'s string insert,
// inlined from "literal" + std::string here (sizes of 2^63 bytes, at negative offsets).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
void ResultStore::export_csv(const std::string& path) const {
  const auto snap = live(impl_).snapshot();
  std::set<std::string> metric_names;
  for (const auto& r : snap.results)
    for (const auto& m : r.metrics) metric_names.insert(m.first);

  std::string out = "sample";
  for (const auto& p : snap.info.parameters) out += "," + csv_field(p);
  out += ",controller,status,t_end,reason";
  for (const auto& m : metric_names) out += "," + csv_field(m);
  out += "\n";
  for (const auto& r : snap.results) {
    out += std::to_string(r.sample);
    const SampleRow* sr = find_sample(snap.samples, r.sample);
    for (std::size_t i = 0; i < snap.info.parameters.size(); ++i)
      out += "," + (sr && i < sr->params.size() ? format_number(sr->params[i]) : std::string());
    out += "," + csv_field(r.controller) + "," + csv_field(r.status) + "," + format_number(r.t_end) + "," +
           csv_field(r.reason);
    for (const auto& name : metric_names) {
      out += ",";
      for (const auto& m : r.metrics)
        if (m.first == name) out += format_number(m.second);
    }
    out += "\n";
  }
  write_file(path, "CSV export", out);
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

void ResultStore::export_json(const std::string& path) const {
  using nlohmann::json;
  const auto snap = live(impl_).snapshot();
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const RunInfo& info = snap.info;
  json j = json::object();
  j["run"] = {{"sweep_text", info.sweep_text},   {"sweep_hash", info.sweep_hash},
              {"base_path", info.base_path},     {"base_text", info.base_text},
              {"seed", info.seed},               {"sasmc_version", info.sasmc_version},
              {"n_samples", info.n_samples},     {"controllers", info.controllers},
              {"parameters", info.parameters},   {"started_at", info.started_at},
              {"finished_at", info.finished_at}, {"status", info.status},
              {"math_path", info.math_path}};
  json rows = json::array();
  for (const auto& r : snap.results) {
    json params = json::object();
    if (const SampleRow* sr = find_sample(snap.samples, r.sample))
      for (std::size_t i = 0; i < info.parameters.size() && i < sr->params.size(); ++i)
        params[info.parameters[i]] = num(sr->params[i]);
    json metrics = json::object();
    for (const auto& [name, v] : r.metrics) metrics[name] = num(v);
    rows.push_back({{"sample", r.sample}, {"params", std::move(params)}, {"controller", r.controller},
                    {"status", r.status}, {"t_end", num(r.t_end)},      {"reason", r.reason},
                    {"metrics", std::move(metrics)}});
  }
  j["rows"] = std::move(rows);
  // Invalid UTF-8 in a text (the sweep file, a reason) is replaced rather than thrown on.
  write_file(path, "JSON export", j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

std::string digest_hex(const std::string& text) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, hash_name(text));
  return buf;
}

}  // namespace sasmc
