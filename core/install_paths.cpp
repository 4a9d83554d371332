#include "core/install_paths.hpp"

#include <system_error>

namespace sphield::core {
namespace fs = std::filesystem;

fs::path executable_path() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe;
}

fs::path installed_data_dir() {
  const fs::path exe = executable_path();
  if (exe.empty()) return {};
  return (exe.parent_path() / ".." / "share" / "sphield").lexically_normal();
}

fs::path installed_materials_dir() {
  const fs::path data = installed_data_dir();
  if (data.empty()) return {};
  const fs::path materials = data / "materials";
  std::error_code ec;
  fs::path resolved = fs::canonical(materials, ec);
  return ec ? materials : resolved;
}

}  // namespace sphield::core
