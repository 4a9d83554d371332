#pragma once
// A material's density, read from the material library without building the material model
// (the layout generator and the study reader need only the density).
#include <filesystem>
#include <string>

namespace sphield::core {

/// [material].density of materials/<name>.toml in SI. Throws InputError if missing.
[[nodiscard]] double material_density(const std::filesystem::path& materials_dir,
                                      const std::string& name);

}  // namespace sphield::core
