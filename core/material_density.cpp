// The one material property the layout needs: [material].density of materials/<name>.toml.
// Only that key is read here; the solver's material reader checks the whole file.
#include "core/material_density.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <string>

#include "core/input_error.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"

namespace sphield::core {

double material_density(const std::filesystem::path& materials_dir, const std::string& name) {
  // A material is a name, never a path: the case file cannot reach outside materials/.
  if (name.empty() || name.find_first_of("/\\") != std::string::npos || name.front() == '.') {
    throw InputError(input_error_text(materials_dir.string(), 0, "material", name,
                                      "a material is a file name in the materials folder"));
  }
  const std::filesystem::path file = materials_dir / (name + ".toml");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(input_error_text(file.string(), 0, "", "",
                                      "no such material file (material '" + name + "')"));
  }
  const toml::table root = parse_toml_file(file);
  const toml::table* material = root["material"].as_table();
  if (material == nullptr) {
    throw InputError(
        input_error_text(file.string(), 0, "material", "", "missing table [material]"));
  }
  const toml::node* node = material->get("density");
  const int line = node != nullptr ? static_cast<int>(node->source().begin.line)
                                   : static_cast<int>(material->source().begin.line);
  if (node == nullptr) {
    throw InputError(
        input_error_text(file.string(), line, "material.density", "", "missing required key"));
  }
  const auto text = node->value<std::string>();
  if (!text) {
    throw InputError(input_error_text(file.string(), line, "material.density", "",
                                      "must be a density with its unit, e.g. \"2700 kg/m^3\""));
  }
  double density = 0;
  try {
    density = parse_quantity(*text, QuantityKind::density);
  } catch (const std::invalid_argument& e) {
    throw InputError(input_error_text(file.string(), line, "material.density", *text, e.what()));
  }
  if (!(density > 0)) {
    throw InputError(
        input_error_text(file.string(), line, "material.density", *text, "must be > 0"));
  }
  return density;
}

}  // namespace sphield::core
