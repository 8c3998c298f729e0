// ResultStore::columns() (store.hpp): the store as columns for statistics, one pass per table.
#include "store_impl.hpp"

#include <numeric>
#include <string_view>

namespace sasmc {

using namespace store_detail;

namespace {

std::string_view text_view(sqlite3_stmt* s, int i) {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return t ? std::string_view(t, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string_view();
}

// The position of `key` in the sorted `v`, trying `hint` and the next one first (the tables are read
// in key order, so one of them is nearly always it); npos when absent.
std::size_t position(const std::vector<long>& v, long key, std::size_t& hint) {
  for (const std::size_t h : {hint, hint + 1})
    if (h < v.size() && v[h] == key) return hint = h;
  const auto it = std::lower_bound(v.begin(), v.end(), key);
  if (it == v.end() || *it != key) return std::string::npos;
  return hint = static_cast<std::size_t>(it - v.begin());
}

}  // namespace

StoreColumns ResultStore::columns(const std::function<bool(const std::string&)>& keep) const {
  using store_detail::in_quotes;
  Impl& s = live(impl_);
  Impl::Txn txn(s, "BEGIN");  // one snapshot for every query
  StoreColumns out;
  const std::size_t P = s.parameters.size();
  auto in_range = [&](sqlite3_int64 v, const std::string& what) {
    if (v < 0 || v >= s.n_samples)
      s.fail(what + " " + std::to_string(v), "samples in [0, " + std::to_string(s.n_samples) + ") (run.n_samples)");
    return static_cast<long>(v);
  };
  {
    const std::string what = "reading the samples";
    const store_detail::Stmt q = s.prepare("SELECT idx FROM samples", what);
    while (s.step(q.get(), what)) out.sample.push_back(in_range(sqlite3_column_int64(q.get(), 0), "sample"));
    std::sort(out.sample.begin(), out.sample.end());
    out.param.assign(P, std::vector<double>(out.sample.size(), std::numeric_limits<double>::quiet_NaN()));
    std::vector<std::uint32_t> filled(out.sample.size(), 0);
    const store_detail::Stmt v = s.prepare("SELECT sample, param, value FROM sample_params", what);
    std::size_t hint = 0;
    while (s.step(v.get(), what)) {
      const std::size_t k = position(out.sample, static_cast<long>(sqlite3_column_int64(v.get(), 0)), hint);
      if (k == std::string::npos) continue;  // not a sample of the samples table (results() ignores it too)
      const sqlite3_int64 j = sqlite3_column_int64(v.get(), 1);
      if (j < 0 || static_cast<std::size_t>(j) >= P || sqlite3_column_type(v.get(), 1) != SQLITE_INTEGER)
        s.fail("sample " + std::to_string(out.sample[k]) + " value of parameter " + store_detail::column_text(v.get(), 1),
               "one value for each of the " + std::to_string(P) + " parameters (positions 0 to " +
                   std::to_string(static_cast<long>(P) - 1) + ")");
      out.param[static_cast<std::size_t>(j)][k] = store_detail::column_double(v.get(), 2);
      ++filled[k];
    }
    for (std::size_t k = 0; k < filled.size(); ++k)
      if (filled[k] != P)
        s.fail("sample " + std::to_string(out.sample[k]) + " with " + std::to_string(filled[k]) + " parameter values",
               std::to_string(P) + ", one per parameter (a consistent sasmc results store)");
  }
  out.controllers.resize(s.controllers.size());
  std::map<std::string, std::size_t, std::less<>> controller_of;
  for (std::size_t c = 0; c < s.controllers.size(); ++c) controller_of[s.controllers[c]] = c;
  // The controller of a row: the last one met, else by name; npos for one the store does not list.
  std::size_t last = std::string::npos;
  auto controller = [&](std::string_view name) {
    if (last != std::string::npos && s.controllers[last] == name) return last;
    const auto it = controller_of.find(name);
    return last = it == controller_of.end() ? std::string::npos : it->second;
  };
  {
    const std::string what = "reading the results";
    const store_detail::Stmt q = s.prepare("SELECT sample, controller, status FROM results", what);
    while (s.step(q.get(), what)) {
      const long sample = in_range(sqlite3_column_int64(q.get(), 0), "result of sample");
      const std::size_t c = controller(text_view(q.get(), 1));
      if (c == std::string::npos) continue;
      const std::string_view st = text_view(q.get(), 2);
      const auto code = std::find(std::begin(StoreColumns::kStatus), std::end(StoreColumns::kStatus), st);
      if (code == std::end(StoreColumns::kStatus))
        s.fail("result status " + in_quotes(std::string(st)), "ok, diverged, failed or failed_limit");
      out.controllers[c].sample.push_back(sample);
      out.controllers[c].status.push_back(static_cast<unsigned char>(code - std::begin(StoreColumns::kStatus)));
    }
    for (std::size_t c = 0; c < out.controllers.size(); ++c) {
      auto& cc = out.controllers[c];
      if (!std::is_sorted(cc.sample.begin(), cc.sample.end())) {
        std::vector<std::size_t> order(cc.sample.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cc.sample[a] < cc.sample[b]; });
        std::vector<long> sm(order.size());
        std::vector<unsigned char> st(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) {
          sm[k] = cc.sample[order[k]];
          st[k] = cc.status[order[k]];
        }
        cc.sample = std::move(sm);
        cc.status = std::move(st);
      }
      if (std::adjacent_find(cc.sample.begin(), cc.sample.end()) != cc.sample.end())
        s.fail("two results of one sample for controller " + in_quotes(s.controllers[c]), "one result per sample and controller");
    }
  }
  {
    const std::string what = "reading the metrics";
    const store_detail::Stmt q = s.prepare("SELECT sample, controller, name, value FROM metrics", what);
    std::vector<std::size_t> hint(out.controllers.size(), 0), next(out.controllers.size(), 0);
    std::vector<std::map<std::string, std::size_t, std::less<>>> metric_of(out.controllers.size());
    while (s.step(q.get(), what)) {
      const long sample = static_cast<long>(sqlite3_column_int64(q.get(), 0));
      const std::string_view cname = text_view(q.get(), 1);
      const std::size_t c = controller(cname);
      if (c == std::string::npos) continue;
      auto& cc = out.controllers[c];
      const std::size_t k = position(cc.sample, sample, hint[c]);
      if (k == std::string::npos)
        s.fail("metrics of sample " + std::to_string(sample) + ", controller " + in_quotes(std::string(cname)) + " without a result",
               "a consistent sasmc results store");
      // The metric: the one after the last (a run's metrics come in one order), else by name.
      const std::string_view name = text_view(q.get(), 2);
      std::size_t m = next[c] < cc.metric_names.size() && cc.metric_names[next[c]] == name ? next[c] : std::string::npos;
      if (m == std::string::npos) {
        const auto it = metric_of[c].find(name);
        if (it != metric_of[c].end()) {
          m = it->second;
        } else if (keep && !keep(std::string(name))) {
          metric_of[c].emplace(std::string(name), std::string::npos);  // left out, asked once
          if (std::find(out.left_out.begin(), out.left_out.end(), name) == out.left_out.end()) out.left_out.emplace_back(name);
        } else {
          m = cc.metric_names.size();
          cc.metric_names.emplace_back(name);
          metric_of[c].emplace(std::string(name), m);
          cc.metric.emplace_back(cc.sample.size(), std::numeric_limits<double>::quiet_NaN());
        }
      }
      if (m == std::string::npos) continue;
      next[c] = m + 1 == cc.metric_names.size() ? 0 : m + 1;
      cc.metric[m][k] = store_detail::column_double(q.get(), 3);
    }
  }
  txn.commit();
  return out;
}

}  // namespace sasmc
