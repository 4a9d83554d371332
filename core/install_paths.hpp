#pragma once
// Where the installed toolchain's data lives, relative to the running executable, so that an
// installed tree can be moved (any --prefix, the .deb's /usr) and a build tree works alike:
//
//   <prefix>/bin/sphield-*                 the binaries (/proc/self/exe)
//   <prefix>/share/sphield/materials/      the material library
//   <prefix>/share/sphield/examples/       example cases and studies
//
// A build tree has the same shape: <build>/bin/ and <build>/share/sphield/materials, a link to
// the source tree's materials/ that CMake makes at configure time (cmake/SphieldInstall.cmake).
// No source-tree path is compiled into a binary.
#include <filesystem>

namespace sphield::core {

/// The running executable (/proc/self/exe), empty if unknown.
[[nodiscard]] std::filesystem::path executable_path();

/// <exe dir>/../share/sphield, lexically normal (whether or not it exists; empty if the
/// executable is unknown).
[[nodiscard]] std::filesystem::path installed_data_dir();

/// installed_data_dir() / "materials", with symbolic links resolved when it exists.
[[nodiscard]] std::filesystem::path installed_materials_dir();

}  // namespace sphield::core
