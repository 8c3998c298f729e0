rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: 3498671396
  starting_time:
    nanoseconds_since_epoch: 1663156800000050000
  message_count: 3835
  relative_file_paths:
    - dfki_00_split_0.mcap
    - dfki_00_split_1.mcap
