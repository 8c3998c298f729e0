// libFuzzer harness for the CDR decoder (hw_replay/cdr.hpp): any bytes, decoded as a
// sensor_msgs/msg/JointState, as a std_msgs/msg/Float64MultiArray and, by the definition-driven
// decoder, as a type with every primitive, fixed and bounded arrays and nested message arrays (the
// "Every" type of tests/bags/generate.mjs), must decode or throw cdr::CdrError; a decoded
// JointState's nanosec is below 1e9, a bounded sequence within its bound. Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "sasmc/hw_replay/cdr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view b(reinterpret_cast<const char*>(data), size);
  static sasmc::cdr::JointState js;  // reused, as the bag reader reuses it
  try {
    sasmc::cdr::decode(b, js);
    if (js.stamp.nanosec >= 1000000000u) std::abort();
  } catch (const sasmc::cdr::CdrError&) {
  }
  static std::vector<double> v;
  try {
    sasmc::cdr::decode_float64_multi_array(b, v);
  } catch (const sasmc::cdr::CdrError&) {
  }
  static sasmc::cdr::FieldReader every(sasmc::cdr::MessageType("pkg/msg/Every", R"(int32 MODE_A=1
bool flag
byte b
char c
int8 i8
uint8 u8 7
int16 i16
uint16 u16
int32 i32
uint32 u32
int64 i64
uint64 u64
float32 f32
float64 f64
string<=10 short_name
float64[3] fixed
float64[<=4] bounded
pkg/Item[] items
Item[2] pair
string[2] labels
float64[] tail
===
MSG: pkg/Item
uint8 kind
float32[] weights
string note
)", "fuzz_cdr"), {"fixed", "bounded", "tail"}, {"labels"});
  try {
    every.decode(b);
    if (every.doubles(0).size() != 3 || every.doubles(1).size() > 4 || every.strings(0).size() != 2) std::abort();
  } catch (const sasmc::cdr::CdrError&) {
  }
  return 0;
}
