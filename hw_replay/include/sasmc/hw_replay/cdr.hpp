// CDR (XCDR1, OMG DDS-XTypes 7.4.3.5; what ROS 2's rmw writes) for the messages a bag's replay reads
// (issue 20): sensor_msgs/msg/JointState, std_msgs/msg/Float64MultiArray. A message starts with the
// 4-byte encapsulation header: 00 01 00 00 is little-endian CDR, the only one ros2 writes on x86 and
// ARM; 00 00 (big-endian) is refused, naming it. Primitives are aligned to their size counted from
// the byte after the header; a string is a uint32 length that counts its NUL, the bytes and the NUL;
// a sequence is a uint32 count and the elements. Every read is bounds-checked: a short message, a
// string without its NUL or a count beyond the message is a CdrError naming the offset. Decoding
// reuses the output's storage: no allocation once it has grown to the message's size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sasmc::cdr {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  std::int64_t ns() const noexcept { return static_cast<std::int64_t>(sec) * 1000000000 + nanosec; }
};

// sensor_msgs/msg/JointState: std_msgs/Header header (builtin_interfaces/Time stamp, string
// frame_id), string[] name, float64[] position, velocity, effort.
struct JointState {
  Time stamp;
  std::string frame_id;
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;
};

// Decode `bytes` into `out` (its vectors keep their capacity). CdrError on a malformed message.
void decode(std::string_view bytes, JointState& out);
// std_msgs/msg/Float64MultiArray: MultiArrayLayout layout (MultiArrayDimension[] dim: string label,
// uint32 size, uint32 stride; uint32 data_offset), float64[] data; `data` receives the data.
void decode_float64_multi_array(std::string_view bytes, std::vector<double>& data);

}  // namespace sasmc::cdr
