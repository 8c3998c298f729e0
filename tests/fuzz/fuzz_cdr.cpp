// libFuzzer harness for the CDR decoder (hw_replay/cdr.hpp): any bytes, decoded as a
// sensor_msgs/msg/JointState and as a std_msgs/msg/Float64MultiArray, must decode or throw
// cdr::CdrError; a decoded JointState's nanosec is below 1e9. Anything else is a finding.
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
  return 0;
}
