#!/usr/bin/env python3
"""Seeds for fuzz_bag (tests/fuzz/bag_corpus/): small MCAP files cut from the split fixture
tests/bags/dfki_00_split/dfki_00_split_0.mcap (its zstd chunks decompressed with the zstd command),
with the three topics fuzz_bag maps (state, command, controller state) and the first few messages
of each. Records after https://mcap.dev/spec: opcode u8, length u64, content.
  seed_plain.mcap    top-level records, no summary (the channels known as they come)
  seed_summary.mcap  the same with a summary (schemas, channels) and a footer pointing at it
  seed_chunked.mcap  the messages in one uncompressed chunk, CRC given
Run from the repository root: python3 tests/fuzz/make_bag_seeds.py"""
import struct, subprocess, zlib

SRC = "tests/bags/dfki_00_split/dfki_00_split_0.mcap"
OUT = "tests/fuzz/bag_corpus/"
MAGIC = b"\x89MCAP0\r\n"
PER_CHANNEL = 6


def records(b):
    p = 0
    while p + 9 <= len(b):
        op = b[p]
        n = struct.unpack_from("<Q", b, p + 1)[0]
        yield op, b[p + 9:p + 9 + n]
        p += 9 + n


def rec(op, content):
    return bytes([op]) + struct.pack("<Q", len(content)) + content


def mstr(s):
    return struct.pack("<I", len(s)) + s


b = open(SRC, "rb").read()
schemas, channels, messages, header = [], [], [], None
seen = {}
for op, c in records(b[8:]):
    if op == 0x01:
        header = c
    if op == 0x06:
        comp_len = struct.unpack_from("<I", c, 28)[0]
        comp = c[32:32 + comp_len]
        data = c[32 + comp_len + 8:]
        if comp == b"zstd":
            data = subprocess.run(["zstd", "-d", "-c"], input=data, stdout=subprocess.PIPE, check=True).stdout
        for op2, c2 in records(data):
            if op2 == 0x03 and c2 not in schemas:
                schemas.append(c2)
            elif op2 == 0x04 and c2 not in channels:
                channels.append(c2)
            elif op2 == 0x05:
                ch = struct.unpack_from("<H", c2, 0)[0]
                if seen.get(ch, 0) < PER_CHANNEL:
                    seen[ch] = seen.get(ch, 0) + 1
                    messages.append(c2)
body = [rec(0x03, s) for s in schemas] + [rec(0x04, c) for c in channels] + [rec(0x05, m) for m in messages]
head = MAGIC + rec(0x01, header)
end = rec(0x0F, struct.pack("<I", 0))


def footer(summary_start):
    return rec(0x02, struct.pack("<QQI", summary_start, 0, 0)) + MAGIC


plain = head + b"".join(body) + end
open(OUT + "seed_plain.mcap", "wb").write(plain + footer(0))
summary = b"".join(rec(0x03, s) for s in schemas) + b"".join(rec(0x04, c) for c in channels)
open(OUT + "seed_summary.mcap", "wb").write(plain + summary + footer(len(plain)))
inner = b"".join(body)
times = [struct.unpack_from("<Q", m, 6)[0] for m in messages]
chunk = struct.pack("<QQQI", min(times), max(times), len(inner), zlib.crc32(inner)) + mstr(b"") + struct.pack("<Q", len(inner)) + inner
open(OUT + "seed_chunked.mcap", "wb").write(head + rec(0x06, chunk) + end + footer(0))
print(len(schemas), "schemas,", len(channels), "channels,", len(messages), "messages")
