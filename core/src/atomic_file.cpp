#include "sasmc/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sasmc/core/errors.hpp"

namespace sasmc {

namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path p(path);
  const auto parent = p.parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::atomic<unsigned> g_counter{0};

}  // namespace

bool fsync_dir(const std::string& dir) noexcept {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int e = errno;
  ::close(fd);
  errno = e;
  return ok;
}

AtomicFile::AtomicFile(std::string path, std::string field) : path_(std::move(path)), field_(std::move(field)) {
  if (path_.empty()) throw InputError(field_, "\"\"", "a file path");
  tmp_ = path_ + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter.fetch_add(1));
  const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    tmp_.clear();
    throw InputError(field_, "\"" + path_ + "\"", "a file that can be written (" + why + ")");
  }
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    ::close(fd);
    ::unlink(tmp_.c_str());
    tmp_.clear();
    throw InputError(field_, "\"" + path_ + "\"", "a file that can be written (out of memory)");
  }
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : path_(std::move(o.path_)), field_(std::move(o.field_)), tmp_(std::move(o.tmp_)), f_(o.f_), done_(o.done_) {
  o.f_ = nullptr;
  o.tmp_.clear();
  o.done_ = true;
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  if (!done_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::fail(const std::string& why) {
  if (f_) std::fclose(f_);
  f_ = nullptr;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  done_ = true;
  throw InputError(field_, "\"" + path_ + "\"", "a file that can be written completely (" + why + ")");
}

void AtomicFile::write(std::string_view bytes) {
  if (!f_) fail("written after commit");
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) fail(std::strerror(errno));
}

void AtomicFile::commit() {
  if (!f_) fail("committed twice");
  if (std::fflush(f_) != 0 || std::ferror(f_)) fail(std::strerror(errno));
  if (::fsync(::fileno(f_)) != 0) fail(std::string("fsync: ") + std::strerror(errno));
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) fail(std::string("close: ") + std::strerror(errno));
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) fail(std::string("rename: ") + std::strerror(errno));
  tmp_.clear();
  done_ = true;
  // The rename is done; a folder that cannot be synced (some network file systems) does not undo it.
  (void)fsync_dir(folder_of(path_));
}

void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& field) {
  AtomicFile f(path, field);
  f.write(bytes);
  f.commit();
}

}  // namespace sasmc
