// ROS 2 bags as robot logs: a rosbag2 sqlite3 bag (.db3, or its folder with
// metadata.yaml) or an MCAP file, read through a mapping file into the logical columns of a log
// (log_csv.hpp), so that replay's four modes and `sasmc convert` take a bag as they take a CSV.
//
// The mapping (TOML; every key checked, errors located):
//   [bag]
//   joints = ["shoulder", "elbow"]     # the model's joints, in its order; JointState names are matched
//                                      # by name (any order, extra joints ignored)
//   time = "header"                    # "header": the JointState's header.stamp; "receive": the bag's
//                                      # receive (log) time. Seconds from the first state message.
//   [state]                            # sensor_msgs/msg/JointState
//   topic = "/joint_states"
//   velocity = true                    # q_dot from velocity[] (false: no q_dot columns)
//   effort = true                      # tau_meas from effort[] (false: no tau_meas columns)
//   [command]                          # optional: std_msgs/msg/Float64MultiArray, data in joint order
//   topic = "/effort_controller/commands"
//   [reference]                        # optional: q_d from a controller's state, any message type
//   topic = "/joint_trajectory_controller/controller_state"
//   names = "joint_names"              # its string[] of joint names (matched by name)
//   positions = "reference.positions"  # q_d: a float64[] per name (default: reference.positions, or
//                                      # desired.positions for control_msgs before Iron)
//   velocities = "reference.velocities"        # optional: q_d_dot
//   accelerations = "reference.accelerations"  # optional: q_d_ddot
//   definition = "State.msg"           # optional: the type's ros2msg text, for a bag that has none
//                                      # (.db3 before schema 4); relative to the mapping file
// The fields are read by the type's own definition (the bag's MCAP schema or message_definitions
// row), so any layout of control_msgs' JointTrajectoryControllerState, or another type, works.
// The columns: q1..qn, q_dot1..qn, tau_meas1..qn; with [command] tau1..taun; with [reference]
// q_d1..n (q_d_dot1.., q_d_ddot1..): the latest command / reference received at or before each state
// message (sample-and-hold, in the bag's receive order); state messages before the first of each are
// skipped and counted.
// A bag folder's metadata.yaml may list several files (a split bag): they are read in its order.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sasmc {

struct BagMapping {
  std::string path;                  // the mapping file, for messages
  std::vector<std::string> joints;
  bool header_time = true;           // time = "header" (else "receive")
  std::string state_topic = "/joint_states";
  bool velocity = true, effort = true;
  std::string command_topic;         // empty: no [command]
  std::string reference_topic;       // empty: no [reference]
  std::string reference_names = "joint_names";
  std::string reference_positions;   // empty: reference.positions, or desired.positions if the type has no reference
  std::string reference_velocities, reference_accelerations;  // empty: not read
  std::string reference_definition;  // a ros2msg file; empty: the bag's
  std::vector<std::string> columns() const;  // the logical columns it gives, in order
};

BagMapping load_bag_mapping(const std::string& path);
// Whether `path` is a bag: a .mcap or .db3 file, or a folder with metadata.yaml.
bool is_bag(const std::string& path);
// How the mapping takes time and aligns the command, for a command's output.
std::string bag_alignment(const BagMapping& map);
// A bag as today's CSV log (sasmc convert): the mapping's columns, every number round-trip exact.
// Returns the rows written.
long convert_bag(const std::string& bag, const BagMapping& map, const std::string& out_csv);

// How a .db3 is opened (it comes from elsewhere; SQLite's settings for untrusted files), as the
// connection reports each setting: "defensive", "trusted_schema (db_config)", "trusted_schema",
// "cell_size_check", "mmap_size". For the tests.
std::map<std::string, long long> db3_open_settings(const std::string& db3);

// One row per state message: its time [s] and the mapping's columns (BagMapping::columns()).
class BagRows {
 public:
  BagRows(const std::string& bag, const BagMapping& map);
  ~BagRows();
  BagRows(const BagRows&) = delete;
  BagRows& operator=(const BagRows&) = delete;
  bool next(double& time, std::vector<double>& values);
  // "FILE: topic T, message I (stamp S ns)" of the last state message, for the caller's errors.
  std::string where() const;
  long skipped_before_command() const noexcept;
  std::string format() const;  // "MCAP (zstd chunks)", "rosbag2 sqlite3, schema 4", ...
  std::string alignment() const;  // bag_alignment(), with the count of skipped state messages

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sasmc
