#!/usr/bin/env python3
"""Seeds for fuzz_cdr_def (tests/fuzz/cdr_def_corpus/): each case of tests/bags/cdr/cases.json (a
ros2msg definition and a CDR message written from it by @foxglove/rosmsg2-serialization) as the
definition, then the message (which starts with a NUL byte, the harness's split).
Run from the repository root: python3 tests/fuzz/make_cdr_def_seeds.py"""
import base64, json, os

os.makedirs("tests/fuzz/cdr_def_corpus", exist_ok=True)
for c in json.load(open("tests/bags/cdr/cases.json")):
    name = c["type"].split("/")[-1]
    with open("tests/fuzz/cdr_def_corpus/" + name + ".seed", "wb") as f:
        f.write(c["definition"].encode() + base64.b64decode(c["cdr"]))
