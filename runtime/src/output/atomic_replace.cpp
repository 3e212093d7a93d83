#include "output/atomic_replace.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include "output/output_error.hpp"

namespace gouge::output {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void throw_errno(const fs::path& path, const std::string& what) {
  throw OutputError(path, what + ": " + std::strerror(errno));
}

// Opens with `flags` and fsyncs, so that what the kernel holds for the file
// (or the directory's entries) reaches the disk.
void sync_path(const fs::path& path, int flags) {
  const int descriptor = ::open(path.c_str(), flags | O_CLOEXEC);
  if (descriptor < 0) throw_errno(path, "cannot open for fsync");
  const int status = ::fsync(descriptor);
  const int saved = errno;
  ::close(descriptor);
  errno = saved;
  if (status != 0) throw_errno(path, "fsync failed");
}

fs::path directory_of(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

}  // namespace

fs::path temporary_path(const fs::path& path) {
  fs::path temporary = path;
  temporary += ".tmp";
  return temporary;
}

void atomic_replace(const fs::path& path,
                    const std::function<void(const fs::path& temporary)>& write) {
  const fs::path temporary = temporary_path(path);
  std::error_code ignored;
  fs::remove(temporary, ignored);
  try {
    write(temporary);
    if (!fs::exists(temporary)) {
      throw OutputError(temporary, "was not created by the writer of " + path.string());
    }
    sync_path(temporary, O_RDONLY);
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
      throw_errno(path, "cannot rename " + temporary.string() + " onto it");
    }
  } catch (...) {
    fs::remove(temporary, ignored);
    throw;
  }
  // Without this the rename itself may be lost in a power cut, leaving the
  // old file (still complete, but older than the caller believes).
  sync_path(directory_of(path), O_RDONLY | O_DIRECTORY);
}

void write_file_atomically(const fs::path& path, std::string_view contents) {
  atomic_replace(path, [contents](const fs::path& temporary) {
    const int descriptor =
        ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (descriptor < 0) throw_errno(temporary, "cannot create");
    std::string_view rest = contents;
    while (!rest.empty()) {
      const ssize_t written = ::write(descriptor, rest.data(), rest.size());
      if (written < 0 && errno == EINTR) continue;
      if (written < 0) {
        const int saved = errno;
        ::close(descriptor);
        errno = saved;
        throw_errno(temporary, "cannot write");
      }
      rest.remove_prefix(static_cast<size_t>(written));
    }
    if (::close(descriptor) != 0) throw_errno(temporary, "cannot close");
  });
}

}  // namespace gouge::output
