#include "core/build_info.hpp"

#include "sphield_revision.hpp"  // generated at build time (cmake/SphieldRevision.cmake)

#ifndef SPHIELD_VERSION
#error "SPHIELD_VERSION must be defined by the build (core/CMakeLists.txt)"
#endif
#ifndef SPHIELD_GIT_REVISION
#error "SPHIELD_GIT_REVISION must be defined by generated/sphield_revision.hpp"
#endif

namespace sphield::core {

std::string sphield_version() { return SPHIELD_VERSION; }

std::string git_revision() {
  const std::string revision = SPHIELD_GIT_REVISION;
  return revision.empty() ? std::string("unknown") : revision;
}

}  // namespace sphield::core
