// The MCAP reader (mcap.hpp), after the published specification (https://mcap.dev/spec): its record
// layouts are transcribed in the parse functions below, field by field.
#include "sasmc/hw_replay/mcap.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

namespace sasmc::mcap {
namespace {

constexpr std::uint64_t kMaxChunk = std::uint64_t{256} << 20;  // rosbag2 writes 4 MiB chunks
constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kDataEnd = 0x0F,
};

// Where a record is, for messages: formatted only when one is needed (a record's parse runs per message).
struct Where {
  const std::string* path;
  std::uint64_t offset;           // of the top-level record (the chunk, for a record inside one)
  std::int64_t in_chunk = -1;     // >= 0: the record's offset inside the chunk's records
  std::string str() const {
    std::string s = *path + ": offset " + std::to_string(offset);
    if (in_chunk >= 0) s += " (chunk), record at " + std::to_string(in_chunk);
    return s;
  }
};

// A bounds-checked little-endian view of one record's content.
class Fields {
 public:
  Fields(std::string_view b, const Where& where) : b_(b), where_(where) {}
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string_view bytes(std::size_t n, const char* what) {
    need(n, what);
    const auto s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string string(const char* what) { return std::string(bytes(get<std::uint32_t>(what), what)); }
  std::string_view rest() {
    const auto s = b_.substr(pos_);
    pos_ = b_.size();
    return s;
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > b_.size() - pos_)
      throw McapError(where_.str() + ": field " + what + " needs " + std::to_string(n) + " bytes, the record has " +
                      std::to_string(b_.size() - pos_) + " left");
  }
  std::string_view b_;
  Where where_;
  std::size_t pos_ = 0;
};

// Schema: id u16, name, encoding (strings), data (u32-prefixed bytes). The same id again must be the
// same schema (a writer repeats records in chunks and the summary); a different one is refused, since
// channels and the messages already read were taken by the first.
void take_schema(Fields& fs, const Where& where, std::map<std::uint16_t, std::shared_ptr<const Schema>>& schemas) {
  const auto id = fs.get<std::uint16_t>("schema.id");
  Schema s;
  s.name = fs.string("schema.name");
  s.encoding = fs.string("schema.encoding");
  s.data = fs.string("schema.data");
  const auto it = schemas.find(id);
  if (it == schemas.end()) {
    schemas.emplace(id, std::make_shared<const Schema>(std::move(s)));
    return;
  }
  const Schema& was = *it->second;
  if (was.name != s.name || was.encoding != s.encoding || was.data != s.data)
    throw McapError(where.str() + ": schema " + std::to_string(id) + " redefined as \"" + s.name + "\" (" + s.encoding +
                    "), it was \"" + was.name + "\" (" + was.encoding + ")" + (was.name == s.name ? " with other data" : "") +
                    ": a schema id names one schema in a file");
}

// Channel: id u16, schema_id u16, topic, message_encoding, metadata (not read). A channel whose schema
// is not known yet is not taken (a message on it is an error when it comes).
// The same id again must be the same channel (topic, encodings, schema); a different one is refused,
// since the messages read so far were taken as the first's.
void take_channel(Fields& fs, const Where& where, const std::map<std::uint16_t, std::shared_ptr<const Schema>>& schemas,
                  std::map<std::uint16_t, Channel>& channels) {
  Channel c;
  c.id = fs.get<std::uint16_t>("channel.id");
  const auto sid = fs.get<std::uint16_t>("channel.schema_id");
  c.topic = fs.string("channel.topic");
  c.message_encoding = fs.string("channel.message_encoding");
  if (sid != 0) {
    const auto it = schemas.find(sid);
    if (it == schemas.end()) return;
    c.schema = it->second;  // shared: channels do not copy their schema's text
  }
  const auto [it, added] = channels.try_emplace(c.id, c);
  const Channel& was = it->second;
  if (!added && (was.topic != c.topic || was.message_encoding != c.message_encoding || was.schema != c.schema))
    throw McapError(where.str() + ": channel " + std::to_string(c.id) + " redefined as topic " + c.topic + " (" +
                    (c.schema ? c.schema->name : std::string("no schema")) + "), it was topic " + was.topic + " (" +
                    (was.schema ? was.schema->name : std::string("no schema")) + ")" +
                    (was.topic == c.topic ? " with another encoding or schema" : "") + ": a channel id names one channel in a file");
}

}  // namespace

struct Reader::Impl {
  File f;
  std::uint64_t file_size = 0, pos = 0;  // of the next record in the file
  std::vector<char> record;              // the current top-level record's content
  std::vector<char> chunk;               // the current chunk's records, uncompressed
  std::size_t chunk_pos = 0, chunk_end = 0;
  std::uint64_t chunk_offset = 0;        // file offset of the chunk record, for messages
  long messages = 0;
  bool done = false;
  LZ4F_dctx* lz4 = nullptr;

  ~Impl() {
    if (lz4) LZ4F_freeDecompressionContext(lz4);
  }

  std::string at(const std::string& path, std::uint64_t off) const { return path + ": offset " + std::to_string(off); }

  void read_exact(const std::string& path, std::uint64_t off, void* dst, std::size_t n) {
    if (n == 0) return;  // an empty record: nothing to read (and dst may be null)
    if (fseeko(f.get(), static_cast<off_t>(off), SEEK_SET) != 0 || std::fread(dst, 1, n, f.get()) != n)
      throw McapError(at(path, off) + ": read error (" + std::string(std::strerror(errno)) + ")");
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  auto& d = *impl_;
  d.f = open_file(path.c_str(), "rb");
  if (!d.f) throw McapError(path + ": cannot be opened for reading (" + std::string(std::strerror(errno)) + ")");
  fseeko(d.f.get(), 0, SEEK_END);
  d.file_size = static_cast<std::uint64_t>(ftello(d.f.get()));
  unsigned char magic[8];
  if (d.file_size < 8) throw McapError(path + ": " + std::to_string(d.file_size) + " bytes: too short for the MCAP magic");
  d.read_exact(path, 0, magic, 8);
  if (std::memcmp(magic, kMagic, 8) != 0) throw McapError(path + ": offset 0: bad magic (not an MCAP file, expected 89 4d 43 41 50 30 0d 0a)");
  d.pos = 8;
  // The summary, when the footer points at one: the channels before the first message.
  constexpr std::uint64_t kFooterRecord = 1 + 8 + 8 + 8 + 4;
  if (d.file_size >= 8 + kFooterRecord + 8) {
    unsigned char tail[kFooterRecord + 8];
    d.read_exact(path, d.file_size - sizeof tail, tail, sizeof tail);
    std::uint64_t len = 0, summary_start = 0;
    std::memcpy(&len, tail + 1, 8);
    std::memcpy(&summary_start, tail + 9, 8);
    if (std::memcmp(tail + kFooterRecord, kMagic, 8) == 0 && tail[0] == kFooter && len == 20 && summary_start >= 8 &&
        summary_start < d.file_size - sizeof tail) {
      std::uint64_t p = summary_start;
      const std::uint64_t end = d.file_size - sizeof tail;
      std::vector<char> buf;
      while (p + 9 <= end) {
        unsigned char h[9];
        d.read_exact(path, p, h, 9);
        std::uint64_t n = 0;
        std::memcpy(&n, h + 1, 8);
        if (n > end - p - 9) break;  // a summary we cannot read is ignored: it is not required
        if (h[0] == kSchema || h[0] == kChannel) {
          buf.resize(static_cast<std::size_t>(n));
          d.read_exact(path, p + 9, buf.data(), buf.size());
          const Where where{&path_, p};
          Fields fs(std::string_view(buf.data(), buf.size()), where);
          if (h[0] == kSchema) take_schema(fs, where, schemas_);
          else take_channel(fs, where, schemas_, channels_);
        }
        p += 9 + n;
      }
      summary_ = !channels_.empty();
    }
  }
}

Reader::~Reader() = default;

bool Reader::next(Message& m) {
  auto& d = *impl_;
  auto message = [&](Fields& fs, const Where& where) {
    m.channel = fs.get<std::uint16_t>("message.channel_id");
    m.sequence = fs.get<std::uint32_t>("message.sequence");
    m.log_time = fs.get<std::uint64_t>("message.log_time");
    m.publish_time = fs.get<std::uint64_t>("message.publish_time");
    m.data = fs.rest();
    m.index = d.messages++;
    if (!channels_.count(m.channel))
      throw McapError(where.str() + ": message " + std::to_string(m.index) + " (log time " + std::to_string(m.log_time) +
                      " ns) on channel " + std::to_string(m.channel) + ", which no Channel record defines before it");
  };
  while (true) {
    // Inside a chunk: its records, in order.
    while (d.chunk_pos < d.chunk_end) {
      const Where where{&path_, d.chunk_offset, static_cast<std::int64_t>(d.chunk_pos)};
      if (d.chunk_end - d.chunk_pos < 9) throw McapError(where.str() + ": truncated inside the chunk (a record header needs 9 bytes)");
      const auto op = static_cast<std::uint8_t>(d.chunk[d.chunk_pos]);
      std::uint64_t n = 0;
      std::memcpy(&n, d.chunk.data() + d.chunk_pos + 1, 8);
      if (n > d.chunk_end - d.chunk_pos - 9)
        throw McapError(where.str() + ": truncated inside the chunk (record of " + std::to_string(n) + " bytes, " +
                        std::to_string(d.chunk_end - d.chunk_pos - 9) + " left)");
      Fields fs(std::string_view(d.chunk.data() + d.chunk_pos + 9, static_cast<std::size_t>(n)), where);
      d.chunk_pos += 9 + static_cast<std::size_t>(n);
      if (op == kSchema) take_schema(fs, where, schemas_);
      else if (op == kChannel) take_channel(fs, where, schemas_, channels_);
      else if (op == kMessage) {
        message(fs, where);
        return true;
      }
    }
    if (d.done || d.pos >= d.file_size) return false;
    // The next top-level record.
    const std::uint64_t off = d.pos;
    const Where where_at{&path_, off};
    if (d.file_size - off < 9) {
      if (d.file_size - off == 8) return false;  // only the closing magic is left
      throw McapError(where_at.str() + ": truncated inside a record (its header needs 9 bytes, the file has " +
                      std::to_string(d.file_size - off) + ")");
    }
    unsigned char h[9];
    d.read_exact(path_, off, h, 9);
    std::uint64_t n = 0;
    std::memcpy(&n, h + 1, 8);
    if (n > d.file_size - off - 9)
      throw McapError(where_at.str() + ": truncated inside a record (opcode 0x" + std::to_string(h[0]) + " of " + std::to_string(n) +
                      " bytes, the file has " + std::to_string(d.file_size - off - 9) + " after its header)");
    d.pos = off + 9 + n;
    const std::uint8_t op = h[0];
    if (op == kDataEnd || op == kFooter) {
      d.done = true;
      return false;
    }
    if (op != kSchema && op != kChannel && op != kMessage && op != kChunk) continue;  // skipped, as the spec asks
    d.record.resize(static_cast<std::size_t>(n));
    d.read_exact(path_, off + 9, d.record.data(), d.record.size());
    Fields fs(std::string_view(d.record.data(), d.record.size()), where_at);
    if (op == kSchema) take_schema(fs, where_at, schemas_);
    else if (op == kChannel) take_channel(fs, where_at, schemas_, channels_);
    else if (op == kMessage) {
      message(fs, where_at);
      return true;
    } else {  // Chunk: message_start_time, message_end_time, uncompressed_size, uncompressed_crc, compression, records
      (void)fs.get<std::uint64_t>("chunk.message_start_time");
      (void)fs.get<std::uint64_t>("chunk.message_end_time");
      const auto size = fs.get<std::uint64_t>("chunk.uncompressed_size");
      const auto crc = fs.get<std::uint32_t>("chunk.uncompressed_crc");
      const std::string compression = fs.string("chunk.compression");
      const auto len = fs.get<std::uint64_t>("chunk.records_length");
      const std::string_view records = fs.bytes(static_cast<std::size_t>(len), "chunk.records");
      // Checked before anything is allocated for it: a corrupt size must not cost memory.
      if (size > kMaxChunk)
        throw McapError(where_at.str() + ": chunk of " + std::to_string(size) + " bytes uncompressed: larger than the " +
                        std::to_string(kMaxChunk >> 20) + " MiB this reader holds");
      if (compression.empty() && len != size)
        throw McapError(where_at.str() + ": uncompressed chunk of " + std::to_string(len) + " bytes, its header says " + std::to_string(size));
      if (compression == "zstd") {
        const unsigned long long framed = ZSTD_getFrameContentSize(records.data(), records.size());
        if (framed == ZSTD_CONTENTSIZE_ERROR) throw McapError(where_at.str() + ": zstd chunk: not a zstd frame");
        if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != size)
          throw McapError(where_at.str() + ": zstd chunk: its frame holds " + std::to_string(framed) + " bytes, the chunk says " + std::to_string(size));
      }
      d.chunk.resize(static_cast<std::size_t>(size));
      if (compression.empty()) {
        if (!records.empty()) std::memcpy(d.chunk.data(), records.data(), records.size());
      } else if (compression == "zstd") {
        const std::size_t got = ZSTD_decompress(d.chunk.data(), d.chunk.size(), records.data(), records.size());
        if (ZSTD_isError(got) || got != size)
          throw McapError(where_at.str() + ": zstd chunk does not decompress to its " + std::to_string(size) + " bytes (" +
                          (ZSTD_isError(got) ? std::string(ZSTD_getErrorName(got)) : std::to_string(got) + " bytes") + ")");
      } else if (compression == "lz4") {
        if (!d.lz4 && LZ4F_isError(LZ4F_createDecompressionContext(&d.lz4, LZ4F_VERSION)))
          throw McapError(where_at.str() + ": cannot create an LZ4 decompression context");
        LZ4F_resetDecompressionContext(d.lz4);
        std::size_t out_size = d.chunk.size(), in_size = records.size();
        const std::size_t r = LZ4F_decompress(d.lz4, d.chunk.data(), &out_size, records.data(), &in_size, nullptr);
        if (LZ4F_isError(r) || r != 0 || out_size != size || in_size != records.size())
          throw McapError(where_at.str() + ": lz4 chunk does not decompress to its " + std::to_string(size) + " bytes (" +
                          (LZ4F_isError(r) ? std::string(LZ4F_getErrorName(r)) : std::to_string(out_size) + " bytes") + ")");
      } else {
        throw McapError(where_at.str() + ": chunk compression \"" + compression + "\": expected \"\", \"lz4\" or \"zstd\"");
      }
      if (crc != 0) {
        const auto got = static_cast<std::uint32_t>(
            crc32(0L, reinterpret_cast<const Bytef*>(d.chunk.data()), static_cast<uInt>(d.chunk.size())));
        if (got != crc)
          throw McapError(where_at.str() + ": chunk CRC-32 " + std::to_string(got) + " does not match the recorded " + std::to_string(crc));
      }
      d.chunk_pos = 0;
      d.chunk_end = d.chunk.size();
      d.chunk_offset = off;
    }
  }
}

}  // namespace sasmc::mcap
