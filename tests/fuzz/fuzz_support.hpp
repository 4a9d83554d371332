#pragma once
// Shared by the fuzz targets: a scratch folder per process, the source tree's folders, and the
// one rule every target checks: a reader either succeeds or throws core::InputError
// (anything else escapes to libFuzzer, which reports it as a crash, as it does for signals,
// sanitizer reports and hangs).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace sphield::fuzz {

inline const std::filesystem::path source_dir{SPHIELD_SOURCE_DIR};

/// A folder of this process under $TMPDIR, made once: scratch/studies/examples/ for a study
/// file, with scratch/cases and scratch/materials linked to the source tree's (so the shipped
/// seeds' relative base-case paths resolve), and scratch/fuzz-materials/ for a material file.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() / ("sphield-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d / "studies" / "examples");
    fs::create_directories(d / "fuzz-materials");
    std::error_code ec;
    fs::create_directory_symlink(source_dir / "cases", d / "cases", ec);
    fs::create_directory_symlink(source_dir / "materials", d / "materials", ec);
    ::setenv("SPHIELD_MATERIALS", (source_dir / "materials").c_str(), 1);
    return d;
  }();
  return dir;
}

inline void write_file(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A finding that is not a crash: a property the reader promises does not hold.
[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}

}  // namespace sphield::fuzz
