// CDR (XCDR1, OMG DDS-XTypes 7.4.3.5; what ROS 2's rmw writes) for the messages a bag's replay reads:
// sensor_msgs/msg/JointState, std_msgs/msg/Float64MultiArray. A message starts with the
// 4-byte encapsulation header: 00 01 00 00 is little-endian CDR, the only one ros2 writes on x86 and
// ARM; 00 00 (big-endian) is refused, naming it. Primitives are aligned to their size counted from
// the byte after the header; a string is a uint32 length that counts its NUL, the bytes and the NUL;
// a sequence is a uint32 count and the elements. Every read is bounds-checked: a short message, a
// string without its NUL or a count beyond the message is a CdrError naming the offset. Decoding
// reuses the output's storage: no allocation once it has grown to the message's size.
// CdrError is an InputError: a message or definition from a bag is user input (exit 2 at the CLI).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sasmc/core/errors.hpp"

namespace sasmc::cdr {

// what() is the located message as given ("SOURCE: line L ...", "CDR offset N: ...").
class CdrError : public InputError {
 public:
  explicit CdrError(const std::string& what)
      : InputError(what, "(malformed)", "a CDR message that fits its type"), what_(what) {}
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string what_;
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

// Decode `bytes` into `out` (its vectors keep their capacity). CdrError on a malformed message, also
// on more than the XCDR1 padding (3 bytes) after its end (a message of another type).
void decode(std::string_view bytes, JointState& out);
// std_msgs/msg/Float64MultiArray: MultiArrayLayout layout (MultiArrayDimension[] dim: string label,
// uint32 size, uint32 stride; uint32 data_offset), float64[] data; `data` receives the data.
void decode_float64_multi_array(std::string_view bytes, std::vector<double>& data);

// -- any message, from its ros2msg definition ------------------------------------------------------
// The definition is the text MCAP's Schema records (encoding "ros2msg") and rosbag2's
// message_definitions table carry: the type's .msg, then per dependency a line of '=' characters,
// "MSG: pkg/Type" and its .msg. Fields are "TYPE NAME [DEFAULT]"; TYPE a primitive (bool, byte,
// char, int8 ... uint64, float32, float64, string, string<=N) or a message type (pkg/Type, or Type of
// the same package; Header is std_msgs/Header), with [] (a sequence), [<=N] (a bounded sequence) or
// [N] (an array of N). Constants (TYPE NAME=VALUE) and comments are skipped. builtin_interfaces/Time
// and Duration are known without a definition. wstring is refused (its encoding is rmw's choice).
//
// A definition comes from the bag, so it is bounded before anything is built or walked from it:
// every violation is a CdrError naming the source, the line, the field and the limit.
// - kMaxDepth: message types nested at most this deep (the root is depth 1; control_msgs'
//   JointTrajectoryControllerState is 3). The cycle check, the walker and the skipper recurse
//   once per level, so this also bounds their stack.
// - kMaxTypes: at most this many MSG: sections (control_msgs' state needs 6).
// - kMaxFields: at most this many fields declared in the text, and at most this many nodes in the
//   root's tree once plain (non-array) nested message fields are expanded (FieldReader builds that
//   tree; a type whose fields nest two of the next type reaches 2^depth nodes).
// - kMaxName: a field name has at most this many characters (each node of the tree keeps its
//   dotted path, for the errors).
// - A fixed array [N] or bound [<=N] is 1 <= N <= 999999999; [0] is refused (rosidl refuses it too),
//   so that every type takes at least one byte and no array loops without consuming bytes.
// Each type's minimum encoded size (a lower bound: alignment padding counted as none, a string as
// its length and NUL, a sequence as its count, an empty message as the one uint8 ROS 2 gives it) is
// computed once; every count, of a sequence or of a fixed array, is checked against the bytes left
// (count x the element's minimum) before anything is allocated or looped over.
inline constexpr std::size_t kMaxDepth = 32;
inline constexpr std::size_t kMaxTypes = 1000;
inline constexpr std::size_t kMaxFields = 100000;
inline constexpr std::size_t kMaxName = 256;

enum class Prim : std::uint8_t {
  none, bool_, byte_, char_, int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, string, wstring
};
enum class Array : std::uint8_t { none, sequence, bounded, fixed };

struct FieldDef {
  std::string name;
  Prim prim = Prim::none;  // none: a message type, `type`
  std::string type;        // "pkg/Type" for a message type; the primitive's name otherwise
  Array array = Array::none;
  std::uint32_t size = 0;  // fixed: the length; bounded: the bound
  int def = -1;            // the message type's index in MessageType
  std::size_t line = 0;    // in the definition text (0: a built-in type's)
  std::uint64_t element_min = 0;  // bytes one element takes at least (set when the type is built)
};

struct MsgDef {
  std::string name;  // "pkg/Type"
  std::vector<FieldDef> fields;
  std::size_t line = 0;        // of its MSG: line (1 for the root)
  std::uint64_t min_size = 0;  // bytes a message of this type takes at least (types the root reaches)
};

class MessageType {
 public:
  // `root` as a bag names it ("control_msgs/msg/JointTrajectoryControllerState" or without "/msg/");
  // `source` names where the text came from, for the errors: CdrError "SOURCE: line L: ...".
  MessageType(const std::string& root, std::string_view text, const std::string& source);
  const std::string& name() const noexcept { return defs_.front().name; }
  // Whether the dotted path (through message fields that are not arrays) names a field.
  bool has(const std::string& path) const;
  const std::vector<MsgDef>& defs() const noexcept { return defs_; }

 private:
  std::vector<MsgDef> defs_;  // [0]: the root
};

// Reads the fields at some paths of a message type, walking (and checking) all of its bytes. Each
// path runs through message fields that are not arrays ("reference.positions") and ends at a float64
// sequence or array (doubles) or a string sequence or array (strings); anything else is a CdrError
// naming the path. decode() reuses the outputs' storage: no allocation once they have grown.
class FieldReader {
 public:
  FieldReader(MessageType type, const std::vector<std::string>& double_paths, const std::vector<std::string>& string_paths);
  ~FieldReader();
  FieldReader(FieldReader&&) noexcept;
  FieldReader& operator=(FieldReader&&) noexcept;
  void decode(std::string_view bytes);
  const std::vector<double>& doubles(std::size_t i) const { return doubles_[i]; }
  const std::vector<std::string>& strings(std::size_t i) const { return strings_[i]; }

 private:
  struct Node;
  MessageType type_;
  std::unique_ptr<std::vector<Node>> root_;
  std::vector<std::vector<double>> doubles_;
  std::vector<std::vector<std::string>> strings_;
};

}  // namespace sasmc::cdr
