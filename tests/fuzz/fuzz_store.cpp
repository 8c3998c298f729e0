// libFuzzer harness for results stores from elsewhere (store.hpp): the input's bytes are written to
// a file, which is then read as `sasmc summary` reads it (ResultStore::open, read-only, and the
// summary's statistics) and through every reading member (run_info, completed_samples, samples,
// results, estimate_points, meta). Any input must either be read or be refused with
// sasmc::InputError; anything else (another exception, a sanitizer report, a timeout, running out
// of memory: counts read from a store must not size allocations unchecked) is a finding, and so is
// a read that changes the file or leaves a file beside it (a read-only open never writes).
// Seeds: tests/fuzz/store_corpus/ (small stores of `sasmc sweep`, see its README).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "sasmc/analysis/sweep/store.hpp"
#include "sasmc/analysis/report/summary.hpp"
#include "sasmc/core/errors.hpp"

namespace fs = std::filesystem;

namespace {

[[noreturn]] void finding(const char* what, const std::string& msg) {
  std::fprintf(stderr, "fuzz_store: %s: %s\n", what, msg.c_str());
  std::abort();
}

// A folder of this process's own, emptied for every input.
const fs::path& folder() {
  static const fs::path d = [] {
    std::string t = (fs::temp_directory_path() / "sasmc_fuzz_store_XXXXXX").string();
    if (!::mkdtemp(t.data())) finding("mkdtemp", t);
    return fs::path(t);
  }();
  return d;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = folder();
  for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path());
  const fs::path db = dir / "fuzz.db";
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream f(db, std::ios::binary);
    f << bytes;
  }
  try {
    sasmc::SummaryOptions o;
    o.chatter_given = true;  // else the nominal run of the store's base scenario is simulated
    o.bootstrap = 20;
    std::ostringstream out;
    sasmc::summary_command(db.string(), o, out);
  } catch (const sasmc::InputError&) {
  }
  try {
    const auto s = sasmc::ResultStore::open(db.string());
    (void)s.run_info();
    (void)s.completed_samples();
    (void)s.samples();
    (void)s.results();
    (void)s.columns();
    (void)s.estimate_points();
    (void)s.meta("estimate");
  } catch (const sasmc::InputError&) {
  }
  if (read_bytes(db) != bytes) finding("a read changed the store", db.string());
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path() != db) finding("a read left a file beside the store", e.path().string());
  return 0;
}
