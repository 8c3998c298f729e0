rosbag2_bagfile_information:
  version: 5
  storage_identifier: sqlite3
  duration:
    nanoseconds: 3498671396
  starting_time:
    nanoseconds_since_epoch: 1663156800000050000
  message_count: 3835
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - dfki_00_split_db3_0.db3
    - dfki_00_split_db3_1.db3
