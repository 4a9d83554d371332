#include "reports/material_records.hpp"

#include <toml++/toml.h>

#include "core/input_error.hpp"
#include "core/toml_reader.hpp"

namespace sphield::reports {

MaterialRecord read_material_record(const std::filesystem::path& materials_dir,
                                    const std::string& name) {
  MaterialRecord record;
  record.name = name;
  record.file = materials_dir / (name + ".toml");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(record.file, ec)) {
    record.error = "no material file " + record.file.string();
    return record;
  }
  toml::table root;
  try {
    root = core::parse_toml_file(record.file);  // size and depth capped
  } catch (const core::InputError& e) {
    record.error = e.what();
    return record;
  }
  auto section_of = [](const std::string& section_name, const toml::table& table) {
    MaterialSection s;
    s.section = section_name;
    s.source = table["source"].value_or(std::string());
    s.notes = table["notes"].value_or(std::string());
    return s;
  };
  if (const toml::table* material = root["material"].as_table()) {
    record.model = (*material)["model"].value_or(std::string());
    record.density = (*material)["density"].value_or(std::string());
    record.sections.push_back(section_of("material", *material));
  } else {
    record.error = record.file.string() + ": no [material] table";
  }
  for (const auto& [key, node] : root) {
    if (key.str() == "material") continue;
    if (const toml::table* table = node.as_table())
      record.sections.push_back(section_of(std::string(key.str()), *table));
  }
  return record;
}

}  // namespace sphield::reports
