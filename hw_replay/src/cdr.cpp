// CDR decoding (cdr.hpp): a bounds-checked little-endian cursor over one message.
#include "sasmc/hw_replay/cdr.hpp"

#include <bit>
#include <cstring>

namespace sasmc::cdr {
namespace {

static_assert(std::endian::native == std::endian::little, "the CDR reader assumes a little-endian host");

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
  T read(const char* what) {
    align(sizeof(T));
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }

  void string(std::string& out, const char* what) {
    const std::uint32_t n = read<std::uint32_t>(what);
    if (n == 0) fail(pos_ - 4, std::string(what) + ": string length 0 (a CDR string counts its NUL, so at least 1)");
    need(n, what);
    if (b_[pos_ + n - 1] != '\0') fail(pos_ + n - 1, std::string(what) + ": string without its NUL terminator");
    out.assign(b_.data() + pos_, n - 1);
    pos_ += n;
  }

  std::uint32_t count(std::size_t element_size, const char* what) {
    const std::uint32_t n = read<std::uint32_t>(what);
    // Each element takes at least element_size bytes: a count beyond what is left is a corrupt message
    // (checked before anything is allocated for it).
    if (static_cast<std::uint64_t>(n) * element_size > b_.size() - pos_)
      fail(pos_ - 4, std::string(what) + ": sequence of " + std::to_string(n) + " elements in the " +
                         std::to_string(b_.size() - pos_) + " bytes left");
    return n;
  }

  void doubles(std::vector<double>& out, const char* what) {
    const std::uint32_t n = count(sizeof(double), what);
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

 private:
  static std::string hex(unsigned v) {
    const char* d = "0123456789abcdef";
    return {d[v >> 4], d[v & 15]};
  }
  [[noreturn]] static void fail(std::size_t at, const std::string& what) {
    throw CdrError("CDR offset " + std::to_string(at) + ": " + what);
  }
  void align(std::size_t n) {
    const std::size_t off = pos_ - 4;  // alignment counts from the byte after the encapsulation header
    pos_ += (n - off % n) % n;
  }
  void need(std::size_t n, const char* what) const {
    if (pos_ > b_.size() || n > b_.size() - pos_)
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
}

}  // namespace sasmc::cdr
