#!/usr/bin/env python3
"""The .db3 fixtures of tests/bags: rosbag2's sqlite3 storage written with Python's
sqlite3 from the CDR bytes that generate.mjs made with @foxglove/rosmsg2-serialization (messages.json),
so that no byte of a fixture comes from sasmc. Three schema versions:
  dfki_00_v2.db3            pre-v3 (Foxy/Galactic): no schema table
  dfki_00_v3/               v3 (Humble): schema and metadata tables, the bag folder with metadata.yaml
  dfki_00_v4.db3            v4 (Iron on): topics.type_description_hash, message_definitions
  dfki_00_split_db3/        v3, split in two files (metadata.yaml lists both), with the controller
                            state topic; schema 3 carries no definitions (dfki_ref_def.toml names
                            JointTrajectoryControllerState.msg)
Run after generate.mjs: python3 make_db3.py (it removes messages.json).
"""
import base64
import json
import os
import sqlite3

here = os.path.dirname(os.path.abspath(__file__))
src = json.load(open(os.path.join(here, "messages.json")))
QOS = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n"


def write(path, version, topics=None, messages=None):
    topics = src["topics"] if topics is None else topics
    messages = src["messages"] if messages is None else messages
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    c = db.cursor()
    if version >= 3:
        c.execute("CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)")
        c.execute("INSERT INTO schema VALUES(?, ?)", (version, "humble" if version == 3 else "iron"))
        c.execute("CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL)")
    if version >= 4:
        c.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
                  "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL, type_description_hash TEXT NOT NULL)")
        c.execute("CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, encoding TEXT NOT NULL, "
                  "encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL)")
    else:
        c.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
                  "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    c.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    c.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    ids = {}
    for i, (topic, type_, definition) in enumerate(topics, start=1):
        if version >= 4:
            c.execute("INSERT INTO topics VALUES(?, ?, ?, 'cdr', ?, '')", (i, topic, type_, QOS))
            c.execute("INSERT INTO message_definitions VALUES(?, ?, 'ros2msg', ?, '')", (i, type_, definition))
        else:
            c.execute("INSERT INTO topics VALUES(?, ?, ?, 'cdr', ?)", (i, topic, type_, QOS))
        ids[topic] = i
    for k, (topic, t, data) in enumerate(messages, start=1):
        c.execute("INSERT INTO messages VALUES(?, ?, ?, ?)", (k, ids[topic], int(t), base64.b64decode(data)))
    db.commit()
    db.close()
    print(f"{os.path.relpath(path, here)}: schema {version}, {len(messages)} messages, {os.path.getsize(path)} bytes")


write(os.path.join(here, "dfki_00_v2.db3"), 2)
os.makedirs(os.path.join(here, "dfki_00_v3"), exist_ok=True)
write(os.path.join(here, "dfki_00_v3", "dfki_00_v3_0.db3"), 3)
times = [int(t) for _, t, _ in src["messages"]]
counts = {topic: sum(1 for m in src["messages"] if m[0] == topic) for topic, _, _ in src["topics"]}
with open(os.path.join(here, "dfki_00_v3", "metadata.yaml"), "w") as f:
    f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n")
    f.write(f"  duration:\n    nanoseconds: {times[-1] - times[0]}\n  starting_time:\n    nanoseconds_since_epoch: {times[0]}\n")
    f.write(f"  message_count: {len(times)}\n  topics_with_message_count:\n")
    for topic, type_, _ in src["topics"]:
        f.write(f"    - topic_metadata:\n        name: {topic}\n        type: {type_}\n        serialization_format: cdr\n"
                f"        offered_qos_profiles: \"\"\n      message_count: {counts[topic]}\n")
    f.write("  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - dfki_00_v3_0.db3\n")
write(os.path.join(here, "dfki_00_v4.db3"), 4)

split = src["split"]
folder = os.path.join(here, "dfki_00_split_db3")
os.makedirs(folder, exist_ok=True)
cut = next(i for i, (topic, t, _) in enumerate(split["messages"]) if topic == "/joint_states" and int(t) > 1663156801750000000)
parts = [split["messages"][:cut], split["messages"][cut:]]
for k, part in enumerate(parts):
    write(os.path.join(folder, f"dfki_00_split_db3_{k}.db3"), 3, split["topics"], part)
times = [int(t) for _, t, _ in split["messages"]]
with open(os.path.join(folder, "metadata.yaml"), "w") as f:
    f.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n")
    f.write(f"  duration:\n    nanoseconds: {times[-1] - times[0]}\n  starting_time:\n    nanoseconds_since_epoch: {times[0]}\n")
    f.write(f"  message_count: {len(times)}\n  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n")
    for k in range(len(parts)):
        f.write(f"    - dfki_00_split_db3_{k}.db3\n")
os.remove(os.path.join(here, "messages.json"))
