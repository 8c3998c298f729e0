// CDR decoding (cdr.hpp): a bounds-checked little-endian cursor over one message.
#include "sasmc/hw_replay/cdr.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <functional>
#include <map>

namespace sasmc::cdr {
namespace {

static_assert(std::endian::native == std::endian::little, "the CDR reader assumes a little-endian host");

// The reads are always inlined: they are the decoder's hot path, and a call each (which g++ chose
// once the definition-driven decoder below shared them) cost the MCAP bag replay about 8 %.
class Cursor {
 public:
  explicit Cursor(std::string_view b) : b_(b) {
    if (b_.size() < 4) fail(0, "a message of " + std::to_string(b_.size()) + " bytes: shorter than the 4-byte encapsulation header");
    const auto u = [&](std::size_t i) { return static_cast<unsigned char>(b_[i]); };
    if (u(0) == 0x00 && u(1) == 0x00)
      fail(0, "big-endian CDR (encapsulation 00 00): not supported (ROS 2 writes little-endian CDR, 00 01)");
    if (!(u(0) == 0x00 && u(1) == 0x01))
      fail(0, "encapsulation " + hex(u(0)) + " " + hex(u(1)) + ": expected 00 01 (little-endian CDR, XCDR1)");
    pos_ = 4;
  }

  template <typename T>
  [[gnu::always_inline]] T read(const char* what) {
    align(sizeof(T));
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  [[gnu::always_inline]] void string(std::string& out, const char* what) {
    const std::uint32_t n = read<std::uint32_t>(what);
    if (n == 0) fail(pos_ - 4, std::string(what) + ": string length 0 (a CDR string counts its NUL, so at least 1)");
    need(n, what);
    if (b_[pos_ + n - 1] != '\0') fail(pos_ + n - 1, std::string(what) + ": string without its NUL terminator");
    out.assign(b_.data() + pos_, n - 1);
    pos_ += n;
  }

  [[gnu::always_inline]] std::uint32_t count(std::uint64_t element_size, const char* what) {
    const std::uint32_t n = read<std::uint32_t>(what);
    // Each element takes at least element_size bytes: a count beyond what is left is a corrupt message
    // (checked before anything is allocated for it).
    if (too_many(n, element_size))
      fail(pos_ - 4, std::string(what) + ": sequence of " + std::to_string(n) + " elements in the " +
                         std::to_string(left()) + " bytes left");
    return n;
  }

  // A fixed array of n elements of at least element_size bytes each: does it fit in what is left?
  void fits(std::uint32_t n, std::uint64_t element_size, const char* what) const {
    if (too_many(n, element_size))
      fail(pos_, std::string(what) + ": fixed array of " + std::to_string(n) + " elements of at least " +
                     std::to_string(element_size) + " bytes each in the " + std::to_string(left()) + " bytes left");
  }

  [[gnu::always_inline]] void doubles(std::vector<double>& out, const char* what) { doubles(out, count(sizeof(double), what), what); }

  // n doubles (a fixed array has no count before it).
  [[gnu::always_inline]] void doubles(std::vector<double>& out, std::uint32_t n, const char* what) {
    if (n == 0) {
      out.clear();
      return;
    }
    align(8);
    need(static_cast<std::size_t>(n) * 8, what);
    out.resize(n);
    std::memcpy(out.data(), b_.data() + pos_, static_cast<std::size_t>(n) * 8);
    pos_ += static_cast<std::size_t>(n) * 8;
  }

  // Past n primitives of `size` bytes (aligned to their size) or one string.
  void skip(std::size_t size, std::uint32_t n, const char* what) {
    if (n == 0) return;
    align(size);
    need(size * n, what);
    pos_ += size * n;
  }
  void skip_string(const char* what) {
    const std::uint32_t n = read<std::uint32_t>(what);
    if (n == 0) fail(pos_ - 4, std::string(what) + ": string length 0 (a CDR string counts its NUL, so at least 1)");
    need(n, what);
    if (b_[pos_ + n - 1] != '\0') fail(pos_ + n - 1, std::string(what) + ": string without its NUL terminator");
    pos_ += n;
  }
  std::size_t left() const noexcept { return pos_ > b_.size() ? 0 : b_.size() - pos_; }
  void at_end(const char* type) const {
    // XCDR1 may pad a message to a multiple of 4 bytes; more than that is not this type's message.
    if (left() > 3) fail(pos_, std::to_string(left()) + " bytes after the end of a " + type + " (a different type?)");
  }

 private:
  static std::string hex(unsigned v) {
    const char* d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }

 public:
  [[noreturn]] static void fail(std::size_t at, const std::string& what) {
    throw CdrError("CDR offset " + std::to_string(at) + ": " + what);
  }

 private:
  bool too_many(std::uint32_t n, std::uint64_t element_size) const noexcept {
    std::uint64_t total = 0;
    return __builtin_mul_overflow(static_cast<std::uint64_t>(n), element_size, &total) || total > left();
  }
  [[gnu::always_inline]] void align(std::size_t n) {
    const std::size_t off = pos_ - 4;  // alignment counts from the byte after the encapsulation header
    pos_ += (n - off % n) % n;
  }
  [[gnu::always_inline]] void need(std::size_t n, const char* what) const {
    if (pos_ > b_.size() || n > b_.size() - pos_) [[unlikely]]
      fail(pos_, std::string(what) + ": needs " + std::to_string(n) + " bytes, the message has " +
                     std::to_string(pos_ > b_.size() ? 0 : b_.size() - pos_) + " left (truncated)");
  }
  std::string_view b_;
  std::size_t pos_ = 0;
};

}  // namespace

void decode(std::string_view bytes, JointState& out) {
  Cursor c(bytes);
  out.stamp.sec = c.read<std::int32_t>("header.stamp.sec");
  out.stamp.nanosec = c.read<std::uint32_t>("header.stamp.nanosec");
  if (out.stamp.nanosec >= 1000000000u)
    throw CdrError("header.stamp.nanosec = " + std::to_string(out.stamp.nanosec) + ": expected < 1e9");
  c.string(out.frame_id, "header.frame_id");
  const std::uint32_t n = c.count(5, "name");  // a string is at least 4 bytes of length and its NUL
  out.name.resize(n);
  for (auto& s : out.name) c.string(s, "name[]");
  c.doubles(out.position, "position");
  c.doubles(out.velocity, "velocity");
  c.doubles(out.effort, "effort");
  c.at_end("sensor_msgs/msg/JointState");
}

void decode_float64_multi_array(std::string_view bytes, std::vector<double>& data) {
  Cursor c(bytes);
  const std::uint32_t dims = c.count(13, "layout.dim");  // label (>= 5 bytes), size, stride
  std::string label;
  for (std::uint32_t i = 0; i < dims; ++i) {
    c.string(label, "layout.dim[].label");
    (void)c.read<std::uint32_t>("layout.dim[].size");
    (void)c.read<std::uint32_t>("layout.dim[].stride");
  }
  (void)c.read<std::uint32_t>("layout.data_offset");
  c.doubles(data, "data");
  c.at_end("std_msgs/msg/Float64MultiArray");
}

// -- ros2msg definitions ---------------------------------------------------------------------------

namespace {

struct PrimInfo {
  const char* name;
  Prim prim;
  std::size_t size;
};
constexpr PrimInfo kPrims[] = {
    {"bool", Prim::bool_, 1},    {"byte", Prim::byte_, 1},     {"char", Prim::char_, 1},     {"int8", Prim::int8, 1},
    {"uint8", Prim::uint8, 1},   {"int16", Prim::int16, 2},    {"uint16", Prim::uint16, 2},  {"int32", Prim::int32, 4},
    {"uint32", Prim::uint32, 4}, {"int64", Prim::int64, 8},    {"uint64", Prim::uint64, 8},  {"float32", Prim::float32, 4},
    {"float64", Prim::float64, 8}, {"string", Prim::string, 0}, {"wstring", Prim::wstring, 0},
};
std::size_t prim_size(Prim p) {
  for (const auto& x : kPrims)
    if (x.prim == p) return x.size;
  return 0;
}

// "pkg/msg/Type" -> "pkg/Type"
std::string normal_name(std::string n) {
  const auto a = n.find('/');
  if (a != std::string::npos && n.compare(a, 5, "/msg/") == 0) n.erase(a, 4);
  return n;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool is_ident(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])))) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::uint32_t parse_count(std::string_view s, const std::function<void(const std::string&)>& fail) {
  if (s.empty() || s.size() > 9) fail("array size \"" + std::string(s) + "\": expected a positive integer");
  std::uint32_t n = 0;
  for (char c : s) {
    if (c < '0' || c > '9') fail("array size \"" + std::string(s) + "\": expected a positive integer");
    n = n * 10 + static_cast<std::uint32_t>(c - '0');
  }
  // [0] would make an element type of no bytes, whose arrays could loop without consuming any.
  if (n == 0) fail("array size \"" + std::string(s) + "\": expected a positive integer (an array of 0 elements is not a ROS 2 type)");
  return n;
}

// a * b and a + b, saturating: a minimum size only needs to be known up to "more than any message".
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}
std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

}  // namespace

MessageType::MessageType(const std::string& root, std::string_view text, const std::string& source) {
  defs_.push_back({normal_name(root), {}, 1, 0});
  std::size_t cur = 0;
  std::size_t line_no = 0;
  std::size_t declared = 0;  // fields in the text, against kMaxFields
  std::map<std::string, std::size_t> index = {{defs_.front().name, 0}};  // type name -> its MsgDef
  auto fail_at = [&](std::size_t line, const std::string& what) {
    throw CdrError(source + ": line " + std::to_string(line) + " of the definition of " + defs_.front().name + ": " + what);
  };
  while (!text.empty()) {
    const auto nl = text.find('\n');
    std::string_view line = text.substr(0, nl);
    text.remove_prefix(nl == std::string_view::npos ? text.size() : nl + 1);
    ++line_no;
    const std::function<void(const std::string&)> fail = [&](const std::string& w) { fail_at(line_no, w); };
    line = trim(line);
    if (line.size() >= 3 && line.find_first_not_of('=') == std::string_view::npos) continue;  // a separator
    if (line.rfind("MSG:", 0) == 0) {
      const std::string name = normal_name(std::string(trim(line.substr(4))));
      if (name.find('/') == std::string::npos) fail("\"MSG: " + name + "\": expected MSG: pkg/Type");
      if (!index.emplace(name, defs_.size()).second) fail("MSG: " + name + " defined twice");
      if (defs_.size() >= kMaxTypes)
        fail("MSG: " + name + ": more than " + std::to_string(kMaxTypes) + " message types in one definition (the limit, kMaxTypes)");
      defs_.push_back({name, {}, line_no, 0});
      cur = defs_.size() - 1;
      continue;
    }
    // A comment starts at the first '#' outside quotes (a quoted default or constant may hold one).
    if (line.find('#') != std::string_view::npos) {
      bool q1 = false, q2 = false;
      for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == '\'' && !q2) q1 = !q1;
        else if (line[i] == '"' && !q1) q2 = !q2;
        else if (line[i] == '#' && !q1 && !q2) {
          line = trim(line.substr(0, i));
          break;
        }
      }
    }
    if (line.empty()) continue;
    const auto sp = line.find_first_of(" \t");
    if (sp == std::string_view::npos) fail("\"" + std::string(line) + "\": expected TYPE NAME");
    std::string_view type = line.substr(0, sp);
    std::string_view rest = trim(line.substr(sp));
    // A constant: NAME=VALUE (spaces around '=' allowed).
    {
      std::size_t i = 0;
      while (i < rest.size() && (std::isalnum(static_cast<unsigned char>(rest[i])) || rest[i] == '_')) ++i;
      const auto after = trim(rest.substr(i));
      if (i > 0 && !after.empty() && after.front() == '=') continue;
    }
    const auto sp2 = rest.find_first_of(" \t");
    const std::string_view name = rest.substr(0, sp2);
    if (!is_ident(name)) fail("field name \"" + std::string(name) + "\": expected a name of letters, digits and _");
    if (name.size() > kMaxName)
      fail("field name of " + std::to_string(name.size()) + " characters: longer than " + std::to_string(kMaxName) + " (the limit, kMaxName)");
    if (++declared > kMaxFields)
      fail("field " + std::string(name) + ": more than " + std::to_string(kMaxFields) + " fields in one definition (the limit, kMaxFields)");
    FieldDef f;
    f.name = std::string(name);
    f.line = line_no;
    if (const auto lb = type.find('['); lb != std::string_view::npos) {
      if (type.back() != ']') fail("type \"" + std::string(type) + "\": expected TYPE[], TYPE[N] or TYPE[<=N]");
      const auto inner = type.substr(lb + 1, type.size() - lb - 2);
      if (inner.empty()) f.array = Array::sequence;
      else if (inner.rfind("<=", 0) == 0) {
        f.array = Array::bounded;
        f.size = parse_count(inner.substr(2), fail);
      } else {
        f.array = Array::fixed;
        f.size = parse_count(inner, fail);
      }
      type = type.substr(0, lb);
    }
    if (const auto le = type.find("<="); le != std::string_view::npos) {  // string<=N: a bounded string
      if (type.substr(0, le) != "string" && type.substr(0, le) != "wstring")
        fail("type \"" + std::string(type) + "\": only strings take a bound <=N");
      (void)parse_count(type.substr(le + 2), fail);
      type = type.substr(0, le);
    }
    for (const auto& p : kPrims)
      if (type == p.name) f.prim = p.prim;
    if (f.prim == Prim::wstring) fail("field " + f.name + ": wstring is not supported (its CDR encoding is the rmw's choice)");
    if (f.prim != Prim::none) {
      f.type = std::string(type);
    } else if (type == "time" || type == "duration") {  // ROS 1 names some definitions still use
      f.type = type == "time" ? "builtin_interfaces/Time" : "builtin_interfaces/Duration";
    } else if (type == "Header") {
      f.type = "std_msgs/Header";
    } else if (type.find('/') != std::string_view::npos) {
      f.type = normal_name(std::string(type));
    } else {
      const std::string& owner = defs_[cur].name;
      f.type = owner.substr(0, owner.find('/')) + "/" + std::string(type);
    }
    defs_[cur].fields.push_back(std::move(f));
  }
  for (const char* b : {"builtin_interfaces/Time", "builtin_interfaces/Duration"}) {
    if (index.count(b)) continue;
    MsgDef t{b, {}, 0, 0};
    for (const auto& [n, p] : {std::pair{"sec", Prim::int32}, std::pair{"nanosec", Prim::uint32}}) {
      FieldDef f;
      f.name = n;
      f.prim = p;
      f.type = p == Prim::int32 ? "int32" : "uint32";
      t.fields.push_back(f);
    }
    index.emplace(b, defs_.size());
    defs_.push_back(std::move(t));
  }
  for (std::size_t k = 0; k < defs_.size(); ++k)
    for (auto& f : defs_[k].fields) {
      if (f.prim != Prim::none) continue;
      const auto it = index.find(f.type);
      if (it == index.end())
        fail_at(defs_[k].line ? defs_[k].line : 1,
                "field " + f.name + " of " + defs_[k].name + ": type " + f.type + " has no definition in the text (no MSG: " + f.type + ")");
      f.def = static_cast<int>(it->second);
    }
  // From the root, depth first: a type may not contain itself (a message of infinite size), nests
  // at most kMaxDepth deep (so the recursion here, in the walker and in the skipper stays within
  // it), and gets its minimum encoded size and the size of its expanded tree (FieldReader's nodes).
  // A type is visited once; the recursion depth is the nesting depth, checked before descending.
  enum : std::uint8_t { unseen, open, done };
  std::vector<std::uint8_t> state(defs_.size(), unseen);
  std::vector<std::size_t> height(defs_.size(), 0);    // levels of nesting below and including it
  std::vector<std::uint64_t> nodes(defs_.size(), 0);  // its fields once plain message fields are expanded
  const std::function<void(std::size_t, std::size_t)> visit = [&](std::size_t d, std::size_t depth) {
    state[d] = open;
    std::uint64_t min = 0, tree = 0;
    std::size_t h = 1;
    for (auto& f : defs_[d].fields) {
      if (f.def >= 0) {
        const auto e = static_cast<std::size_t>(f.def);
        if (state[e] == open)
          fail_at(f.line ? f.line : 1, "type " + defs_[e].name + " contains itself (through " + defs_[d].name + "." + f.name + ")");
        if (state[e] == unseen) {
          if (depth + 1 > kMaxDepth)
            fail_at(f.line ? f.line : 1, "field " + f.name + " of " + defs_[d].name + ": message types nested deeper than " +
                                             std::to_string(kMaxDepth) + " levels (the limit, kMaxDepth)");
          visit(e, depth + 1);
        }
        if (depth + height[e] > kMaxDepth)
          fail_at(f.line ? f.line : 1, "field " + f.name + " of " + defs_[d].name + ": message types nested deeper than " +
                                           std::to_string(kMaxDepth) + " levels (the limit, kMaxDepth)");
        h = std::max(h, 1 + height[e]);
        f.element_min = defs_[e].min_size;
      } else {
        f.element_min = f.prim == Prim::string ? 5 : prim_size(f.prim);  // a string: its uint32 length and its NUL
      }
      const std::uint64_t field_min = f.array == Array::none    ? f.element_min
                                      : f.array == Array::fixed ? sat_mul(f.size, f.element_min)
                                                                : 4;  // a sequence: its count, perhaps no element
      min = sat_add(min, field_min);
      tree = sat_add(tree, 1);
      if (f.def >= 0 && f.array == Array::none) tree = sat_add(tree, nodes[static_cast<std::size_t>(f.def)]);
    }
    defs_[d].min_size = defs_[d].fields.empty() ? 1 : min;  // ROS 2 gives an empty message one uint8 member
    height[d] = h;
    nodes[d] = tree;
    state[d] = done;
  };
  visit(0, 1);
  if (nodes[0] > kMaxFields)
    fail_at(1, "type " + defs_.front().name + " expands to " + (nodes[0] == UINT64_MAX ? std::string("more than 2^64") : std::to_string(nodes[0])) +
                   " fields through its nested message fields: more than " + std::to_string(kMaxFields) + " (the limit, kMaxFields)");
}

bool MessageType::has(const std::string& path) const {
  std::size_t d = 0, start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const FieldDef* f = nullptr;
    for (const auto& x : defs_[d].fields)
      if (x.name == part) f = &x;
    if (!f) return false;
    if (dot == std::string::npos) return true;
    if (f->def < 0 || f->array != Array::none) return false;
    d = static_cast<std::size_t>(f->def);
    start = dot + 1;
  }
}

// -- reading fields by path -------------------------------------------------------------------------

struct FieldReader::Node {
  const FieldDef* field = nullptr;
  int doubles = -1, strings = -1;  // the output slot it fills, if any
  std::vector<Node> children;      // a message field that is not an array: its fields, with their slots
  std::string path;
};

namespace {

void skip_message(const std::vector<MsgDef>& defs, int d, Cursor& c);

// How many elements field f has here: 1 (not an array), its length (fixed: no count in the bytes),
// or the sequence's count (read, and checked against a bound).
// Every count is checked against the bytes left (count x the element's minimum size) before the
// caller allocates or loops for it; a fixed array's count comes from the definition, not the bytes,
// and is checked the same way.
std::uint32_t element_count(const FieldDef& f, Cursor& c, const char* what) {
  if (f.array == Array::none) return 1;
  if (f.array == Array::fixed) {
    c.fits(f.size, f.element_min, what);
    return f.size;
  }
  const std::uint32_t n = c.count(f.element_min, what);
  if (f.array == Array::bounded && n > f.size)
    Cursor::fail(0, std::string(what) + ": " + std::to_string(n) + " elements in a sequence bounded by " + std::to_string(f.size));
  return n;
}

void skip_field(const std::vector<MsgDef>& defs, const FieldDef& f, Cursor& c) {
  const char* what = f.name.c_str();
  const std::uint32_t n = element_count(f, c, what);
  if (f.prim == Prim::string) {
    for (std::uint32_t i = 0; i < n; ++i) c.skip_string(what);
  } else if (f.prim == Prim::none) {
    for (std::uint32_t i = 0; i < n; ++i) skip_message(defs, f.def, c);
  } else {
    c.skip(prim_size(f.prim), n, what);
  }
}

void skip_message(const std::vector<MsgDef>& defs, int d, Cursor& c) {
  const auto& m = defs[static_cast<std::size_t>(d)];
  if (m.fields.empty()) {  // ROS 2 gives an empty message one uint8 member
    c.skip(1, 1, m.name.c_str());
    return;
  }
  for (const auto& f : m.fields) skip_field(defs, f, c);
}

}  // namespace

FieldReader::FieldReader(MessageType type, const std::vector<std::string>& double_paths, const std::vector<std::string>& string_paths)
    : type_(std::move(type)), root_(std::make_unique<std::vector<Node>>()) {
  const auto& defs = type_.defs();
  // The root's fields, with each message field that is not an array expanded (its own nodes), so that
  // a path's slot sits on its node.
  const std::function<void(std::vector<Node>&, int, const std::string&)> expand = [&](std::vector<Node>& out, int d,
                                                                                     const std::string& prefix) {
    for (const auto& f : defs[static_cast<std::size_t>(d)].fields) {
      Node n;
      n.field = &f;
      n.path = prefix + f.name;
      if (f.prim == Prim::none && f.array == Array::none) expand(n.children, f.def, n.path + ".");
      out.push_back(std::move(n));
    }
  };
  expand(*root_, 0, "");
  auto find = [&](const std::string& path) -> Node* {
    std::vector<Node>* level = root_.get();
    Node* hit = nullptr;
    std::size_t start = 0;
    while (true) {
      const auto dot = path.find('.', start);
      const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      hit = nullptr;
      std::string names;
      for (auto& n : *level) {
        names += (names.empty() ? "" : ", ") + n.field->name;
        if (n.field->name == part) hit = &n;
      }
      if (!hit)
        throw CdrError("field \"" + path + "\": " + type_.name() + " has no field \"" + part + "\"" +
                       (start ? " at " + path.substr(0, start - 1) : std::string()) + " (its fields: " + names + ")");
      if (dot == std::string::npos) return hit;
      if (hit->children.empty())
        throw CdrError("field \"" + path + "\": " + hit->path + " is " +
                       (hit->field->array != Array::none ? "an array" : "a " + hit->field->type) + ", not a message to look into");
      level = &hit->children;
      start = dot + 1;
    }
  };
  // Each path's node gets its output slot, after a check of the field's type.
  auto mark = [&](const std::string& p, Prim prim, const char* expected, auto& outputs, int Node::*slot) {
    Node* n = find(p);
    if (n->field->prim != prim || n->field->array == Array::none)
      throw CdrError("field \"" + p + "\": a " + n->field->type + (n->field->array != Array::none ? "[]" : "") + ", expected " + expected);
    n->*slot = static_cast<int>(outputs.size());
    outputs.emplace_back();
  };
  for (const auto& p : double_paths) mark(p, Prim::float64, "a float64[] (one value per joint)", doubles_, &Node::doubles);
  for (const auto& p : string_paths) mark(p, Prim::string, "a string[] (the joint names)", strings_, &Node::strings);
}

FieldReader::~FieldReader() = default;
FieldReader::FieldReader(FieldReader&&) noexcept = default;
FieldReader& FieldReader::operator=(FieldReader&&) noexcept = default;

void FieldReader::decode(std::string_view bytes) {
  Cursor c(bytes);
  const auto& defs = type_.defs();
  const std::function<void(const std::vector<Node>&)> walk = [&](const std::vector<Node>& nodes) {
    for (const auto& n : nodes) {
      const FieldDef& f = *n.field;
      if (!n.children.empty()) {
        walk(n.children);
      } else if (n.doubles >= 0) {
        c.doubles(doubles_[static_cast<std::size_t>(n.doubles)], element_count(f, c, n.path.c_str()), n.path.c_str());
      } else if (n.strings >= 0) {
        auto& out = strings_[static_cast<std::size_t>(n.strings)];
        out.resize(element_count(f, c, n.path.c_str()));
        for (auto& s : out) c.string(s, n.path.c_str());
      } else if (f.prim == Prim::none && f.array == Array::none) {
        skip_message(defs, f.def, c);  // an empty message (no children)
      } else {
        skip_field(defs, f, c);
      }
    }
  };
  walk(*root_);
  c.at_end(type_.name().c_str());
}

}  // namespace sasmc::cdr
