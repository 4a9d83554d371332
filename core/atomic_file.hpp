#pragma once
// Crash- and disk-full-safe file replacement, used by every writer of run and layout files
// (HDF5 particle files and checkpoints, VTU/PVD, JSON, CSV):
//   1. the bytes go to FILE.tmp in FILE's folder, written in full and fsync'd;
//   2. FILE.tmp is renamed over FILE (atomic on POSIX), then the folder is fsync'd.
// A failure at any step (ENOSPC, EFBIG, EIO, ...) removes FILE.tmp, leaves FILE as it was (the
// previous checkpoint stays restartable) and throws IoError with one line naming FILE and the
// system's reason. The binaries print it as "error: ..." and exit with status 1.
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace sphield::core {

/// An output could not be written (disk full, file too large, permission, I/O error).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Replaces file with bytes as described above. Throws IoError.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

/// Steps 1-2 for a temporary file another library has already written and closed (tmp must be
/// in file's folder): fsync tmp, rename it over file, fsync the folder. On failure tmp is
/// removed and IoError thrown.
void commit_file(const std::filesystem::path& tmp, const std::filesystem::path& file);

}  // namespace sphield::core
