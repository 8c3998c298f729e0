// An owned C stdio file: closed by its destructor on every path, exceptions included (a reader
// whose constructor throws after fopen never runs its own destructor; a member of this type is
// destroyed all the same).
#pragma once

#include <cstdio>
#include <memory>

namespace sasmc {

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// fopen into an owned File (null when it fails; errno says why).
inline File open_file(const char* path, const char* mode) noexcept { return File(std::fopen(path, mode)); }

}  // namespace sasmc
