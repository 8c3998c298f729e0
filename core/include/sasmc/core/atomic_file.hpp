// Output files written whole or not at all. Every file sasmc writes for a user (CSV logs, JSON
// results, exports, report pages and figures, sample scenarios) goes through AtomicFile: the bytes
// go to a temporary file in the target's own folder (so the rename stays on one file system),
// commit() flushes it to disk (fsync), renames it onto the target and fsyncs the folder, so that a
// reader, a crash or a power loss sees the old file or the whole new one, never a part. A writer
// destroyed without commit() (an error half-way, an exception) removes its temporary file: the
// target is untouched and nothing is left beside it.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace sasmc {

class AtomicFile {
 public:
  // Creates the temporary file beside `path` ("PATH.partial-PID-K", created exclusively, mode 0666
  // minus the umask). `field` names the option or key the path came from, for the errors: an
  // InputError(field, "\"path\"", "a file that can be written (why)").
  AtomicFile(std::string path, std::string field);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& o) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  ~AtomicFile();  // without commit(): the temporary file is removed

  // The stdio stream of the temporary file (buffered; for fwrite/fprintf in loops).
  std::FILE* stream() noexcept { return f_; }
  void write(std::string_view bytes);  // throws on a short write
  // Flush, fsync, close, rename onto the path, fsync the folder. Throws InputError naming the path
  // (and removes the temporary file) when any of them fails. Once only.
  void commit();
  bool committed() const noexcept { return done_; }
  const std::string& path() const noexcept { return path_; }

 private:
  [[noreturn]] void fail(const std::string& why);
  std::string path_, field_, tmp_;
  std::FILE* f_ = nullptr;
  bool done_ = false;
};

// The whole file in one call (a text already built in memory).
void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& field);

// fsync of a folder, so that a rename or a new file in it survives a power loss. False (errno set)
// when the folder cannot be opened or synced.
bool fsync_dir(const std::string& dir) noexcept;

}  // namespace sasmc
