#pragma once
// The materials of a shield as the report lists them: materials/<name>.toml read loosely (the
// solver's reader is the strict one) for the model, the density and the source of every section.
#include <filesystem>
#include <string>
#include <vector>

namespace sphield::reports {

struct MaterialSection {
  std::string section;  // "material", "eos", "elastic", ...
  std::string source;   // the section's source ("" when none is given)
  std::string notes;    // the section's notes ("" when none)
};

struct MaterialRecord {
  std::string name;
  std::filesystem::path file;
  std::string model;                      // [material].model
  std::string density;                    // [material].density as written ("2703 kg/m^3")
  std::vector<MaterialSection> sections;  // [material] first, then in file order
  std::string error;                      // why the file could not be read ("" when it was)
};

/// Reads materials_dir/<name>.toml. Never throws: a missing or unparsable file gives a record
/// with error set.
[[nodiscard]] MaterialRecord read_material_record(const std::filesystem::path& materials_dir,
                                                  const std::string& name);

}  // namespace sphield::reports
