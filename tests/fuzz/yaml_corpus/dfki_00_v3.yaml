rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: 3498671396
  starting_time:
    nanoseconds_since_epoch: 1663156800000050000
  message_count: 3486
  topics_with_message_count:
    - topic_metadata:
        name: /joint_states
        type: sensor_msgs/msg/JointState
        serialization_format: cdr
        offered_qos_profiles: ""
      message_count: 1743
    - topic_metadata:
        name: /effort_controller/commands
        type: std_msgs/msg/Float64MultiArray
        serialization_format: cdr
        offered_qos_profiles: ""
      message_count: 1743
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - dfki_00_v3_0.db3
