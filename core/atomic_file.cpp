// write_file_atomically / commit_file: temporary file, fsync, rename, fsync of the folder.
#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace sphield::core {

namespace {

namespace fs = std::filesystem;

fs::path temporary_for(const fs::path& file) {
  fs::path tmp = file;
  tmp += ".tmp";
  return tmp;
}

[[noreturn]] void fail(const fs::path& file, const std::string& what, int error) {
  throw IoError(file.string() + ": " + what + ": " + std::strerror(error) +
                " (the previous file, if any, is kept)");
}

/// Closes fd; returns errno of the first failure of fsync or close (0 if none).
int sync_and_close(int fd) {
  int error = 0;
  if (::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

/// fsync of the folder holding file, so that the rename survives a power cut. File systems that
/// cannot sync a folder (EINVAL) are not an error.
void sync_folder(const fs::path& file) {
  fs::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void remove_quietly(const fs::path& tmp) {
  std::error_code ignored;
  fs::remove(tmp, ignored);
}

void rename_into_place(const fs::path& tmp, const fs::path& file) {
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int error = errno;
    remove_quietly(tmp);
    fail(file, "cannot rename " + tmp.filename().string() + " into place", error);
  }
  sync_folder(file);
}

}  // namespace

void write_file_atomically(const fs::path& file, std::string_view bytes) {
  const fs::path tmp = temporary_for(file);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(file, "cannot create " + tmp.filename().string(), errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      remove_quietly(tmp);
      fail(file, "cannot write", error);
    }
    done += static_cast<std::size_t>(n);
  }
  if (const int error = sync_and_close(fd); error != 0) {
    remove_quietly(tmp);
    fail(file, "cannot write", error);
  }
  rename_into_place(tmp, file);
}

void commit_file(const fs::path& tmp, const fs::path& file) {
  const int fd = ::open(tmp.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    remove_quietly(tmp);
    fail(file, "cannot reopen " + tmp.filename().string(), error);
  }
  if (const int error = sync_and_close(fd); error != 0) {
    remove_quietly(tmp);
    fail(file, "cannot write", error);
  }
  rename_into_place(tmp, file);
}

}  // namespace sphield::core
