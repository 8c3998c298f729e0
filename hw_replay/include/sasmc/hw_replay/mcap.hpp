// A streaming reader of MCAP files (https://mcap.dev/spec, version 0): the magic, then
// records (opcode u8, length u64, content), little-endian. Messages come in file order, from the
// data section and from inside Chunk records: uncompressed, "lz4" (the LZ4 frame format, liblz4)
// or "zstd" (libzstd), the uncompressed CRC-32 checked when the chunk gives one (zlib). Schema and
// Channel records are kept; indexes, attachments and metadata are skipped; an unknown opcode is
// skipped as the spec asks. The summary section is read when the footer points at one, to know the
// channels before the first message; it is never required. Memory: the largest chunk, once.
// A chunk may hold up to 256 MiB uncompressed. Every malformation is an McapError naming the file
// and the byte offset: a bad magic, a record or
// a chunk that ends past the file or the chunk (truncated), a CRC that fails, an unknown compression,
// a message on a channel never defined, a Schema or Channel record whose id was defined before with
// other content (the summary's and the data section's must agree; the spec identifies each by its id).
// McapError is an InputError: an MCAP file is user input (exit 2 at the CLI).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sasmc/core/errors.hpp"
#include "sasmc/core/file.hpp"

namespace sasmc::mcap {

// what() is the located message as given ("FILE: offset N: ...").
class McapError : public InputError {
 public:
  explicit McapError(const std::string& what) : InputError(what, "(malformed)", "a valid MCAP file (https://mcap.dev/spec)"), what_(what) {}
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string what_;
};

struct Schema {
  std::string name, encoding, data;  // data: the definition ("ros2msg": the .msg text and its dependencies)
};

struct Channel {
  std::uint16_t id = 0;
  std::string topic, message_encoding;
  std::shared_ptr<const Schema> schema;  // null for schema id 0 (shared by the channels that name it)
  const std::string& schema_name() const noexcept { return schema ? schema->name : empty(); }
  const std::string& schema_encoding() const noexcept { return schema ? schema->encoding : empty(); }
  const std::string& schema_data() const noexcept { return schema ? schema->data : empty(); }

 private:
  static const std::string& empty() noexcept {
    static const std::string e;
    return e;
  }
};

struct Message {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;  // ns
  std::string_view data;                          // valid until the next call of next()
  long index = 0;                                 // 0, 1, ... in file order, over all channels
};

class Reader {
 public:
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The next message in file order; false after the data section.
  bool next(Message& m);
  // The channels known so far (from the summary when the file has one, else as they come).
  const std::map<std::uint16_t, Channel>& channels() const noexcept { return channels_; }
  bool has_summary() const noexcept { return summary_; }
  const std::string& path() const noexcept { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::shared_ptr<const Schema>> schemas_;
  bool summary_ = false;
  friend struct Impl;
};

}  // namespace sasmc::mcap
