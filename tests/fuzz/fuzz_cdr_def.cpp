// libFuzzer harness for the definition-driven CDR decoder (hw_replay/cdr.hpp): an input is a ros2msg
// definition, then a CDR message, split at the first NUL byte (a definition is text, and a CDR
// message starts with its encapsulation header 00 01 00 00). The definition becomes a MessageType
// "pkg/msg/Fuzz"; the reader takes every float64 and string array or sequence the root's tree
// reaches through plain message fields (at most 4 of each), and decodes the message. Each step must
// succeed or throw cdr::CdrError (an InputError); a fixed array must come back at its length, a
// bounded sequence within its bound. Anything else (another exception, a sanitizer report, a hang,
// memory beyond -rss_limit_mb) is a finding. Seeds: tests/fuzz/cdr_def_corpus/ (make_cdr_def_seeds.py).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "sasmc/hw_replay/cdr.hpp"

namespace {

using namespace sasmc::cdr;

struct Picked {
  std::vector<std::string> doubles, strings;
  std::vector<const FieldDef*> double_fields, string_fields;
};

void pick(const MessageType& t, std::size_t d, const std::string& prefix, Picked& out) {
  for (const auto& f : t.defs()[d].fields) {
    if (f.def >= 0 && f.array == Array::none) {
      pick(t, static_cast<std::size_t>(f.def), prefix + f.name + ".", out);
    } else if (f.array != Array::none && f.prim == Prim::float64 && out.doubles.size() < 4) {
      out.doubles.push_back(prefix + f.name);
      out.double_fields.push_back(&f);
    } else if (f.array != Array::none && f.prim == Prim::string && out.strings.size() < 4) {
      out.strings.push_back(prefix + f.name);
      out.string_fields.push_back(&f);
    }
  }
}

bool size_ok(const FieldDef& f, std::size_t n) {
  if (f.array == Array::fixed) return n == f.size;
  if (f.array == Array::bounded) return n <= f.size;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const auto nul = in.find('\0');
  const std::string_view def = in.substr(0, nul), bytes = nul == std::string_view::npos ? std::string_view() : in.substr(nul);
  try {
    MessageType t("pkg/msg/Fuzz", def, "fuzz.msg");
    Picked p;
    pick(t, 0, "", p);
    FieldReader r(t, p.doubles, p.strings);
    r.decode(bytes);
    for (std::size_t i = 0; i < p.doubles.size(); ++i)
      if (!size_ok(*p.double_fields[i], r.doubles(i).size())) std::abort();
    for (std::size_t i = 0; i < p.strings.size(); ++i)
      if (!size_ok(*p.string_fields[i], r.strings(i).size())) std::abort();
  } catch (const CdrError&) {
  }
  return 0;
}
