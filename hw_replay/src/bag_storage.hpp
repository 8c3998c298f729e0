// Internal to hw_replay/src/: the messages of a bag whatever its storage (the mapping's topics and
// their roles, one message, the Storage interface), shared by bag_storage.cpp (MCAP, .db3, a bag
// folder's metadata.yaml) and bag.cpp (the rows).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sasmc/core/errors.hpp"

namespace sasmc::bag_detail {

// -- the messages of a bag, whatever its storage ----------------------------------------------------

enum class Topic : std::uint8_t { other, state, command, reference };

// The mapping's topics and their roles.
struct Wanted {
  std::string state, command, reference;
  Topic role(std::string_view topic) const {
    if (topic == state) return Topic::state;
    if (!command.empty() && topic == command) return Topic::command;
    if (!reference.empty() && topic == reference) return Topic::reference;
    return Topic::other;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> v = {state};
    if (!command.empty()) v.push_back(command);
    if (!reference.empty()) v.push_back(reference);
    return v;
  }
  // The type a role's messages are decoded as ("" for the reference: any type, by its definition).
  static const char* type_of(Topic t) {
    return t == Topic::state ? "sensor_msgs/msg/JointState" : t == Topic::command ? "std_msgs/msg/Float64MultiArray" : "";
  }
  // A topic of the mapping must carry its role's type: the decoders would otherwise read the bytes
  // of another type as theirs. Checked once per topic (db3) or channel (MCAP), whether or not the
  // bag announces its topics up front.
  static void check_type(const std::string& file, std::string_view topic, Topic role, const std::string& type) {
    const std::string expected = type_of(role);
    if (!expected.empty() && type != expected)
      throw InputError(file + ": topic " + std::string(topic), type.empty() ? std::string("(no type)") : "type " + type, expected);
  }
};

struct BagMessage {
  Topic which = Topic::other;  // the mapping's state or command topic
  std::string_view topic;
  std::string_view data;
  std::int64_t receive_ns = 0;
  long index = 0;  // in the bag's order
};

class Storage {
 public:
  virtual ~Storage() = default;
  virtual bool next(BagMessage& m) = 0;
  // topic -> type, as far as the bag says before the messages (all for .db3; MCAP: its summary).
  virtual std::map<std::string, std::string> topics() const = 0;
  virtual bool topics_complete() const = 0;
  virtual std::string format() const = 0;
  virtual std::string file() const = 0;
  // The ros2msg definition of a topic's type as the bag carries it ("" when it has none).
  virtual std::string definition(const std::string& topic) const = 0;
};

// A bag file's storage: MCAP if is_mcap, else rosbag2 sqlite3 (.db3).
std::unique_ptr<Storage> open_storage(const std::string& file, bool is_mcap, const Wanted& wanted);

// A bag's files: the file itself, or a bag folder's (metadata.yaml), in its order; is_mcap set.
std::vector<std::string> bag_files(const std::string& path, bool& is_mcap);

}  // namespace sasmc::bag_detail
