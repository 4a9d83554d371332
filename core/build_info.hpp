#pragma once
// Provenance of this build, for the files the toolchain writes (summary.json, post.json,
// study.json: keys sphield_version and git_revision) and the reports that show them.
//   sphield_version()  the project version, CMake project(VERSION ...), e.g. "0.1.0"
//   git_revision()     `git rev-parse --short HEAD` of the source tree at build time
//                      (generated/sphield_revision.hpp, rewritten by every build when the
//                      commit changed: cmake/SphieldRevision.cmake), or "unknown" when the
//                      sources are not a git checkout (a tarball) or git is missing
// Kept behind functions (one translation unit sees the revision header) so that a new commit
// recompiles that file only and callers do not depend on the macros.
#include <string>

namespace sphield::core {

[[nodiscard]] std::string sphield_version();
[[nodiscard]] std::string git_revision();

}  // namespace sphield::core
