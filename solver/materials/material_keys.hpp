#pragma once
// The keys of a material file (materials/<NAME>.toml), declared once (core/parameters.hpp):
// [material] and [eos], which every model reads, and the sections of each model. The readers
// (material_library.cpp, metal_damage_reader.cpp, composite_damage_reader.cpp) take kinds,
// defaults and ranges from these tables; docs/material-reference.md is generated from them.
//
// Free-text keys (source, notes, description) have type "text". A key a model accepts without
// reading it (the other model's key in a file that runs either) has the default "not read".
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/parameters.hpp"

namespace sphield::solver {

/// [material] and [eos].
[[nodiscard]] const core::KeyTable& material_common_keys();
/// The sections of model = "hydro" and "elastic_plastic" (hydro reads none of them).
[[nodiscard]] const core::KeyTable& elastic_plastic_keys();
/// The sections of model = "metal_damage".
[[nodiscard]] const core::KeyTable& metal_damage_keys();
/// The sections of model = "composite_damage".
[[nodiscard]] const core::KeyTable& composite_damage_keys();
/// The table of a model's own sections ("hydro" and "elastic_plastic" share one).
[[nodiscard]] const core::KeyTable& model_keys(std::string_view model);

/// The top-level sections a file of the model may have: [material], [eos] and the model's own.
[[nodiscard]] std::vector<std::string> model_sections(std::string_view model);
/// The keys of section that a file must give ("shear_modulus" for metal_damage's "elastic").
[[nodiscard]] std::string required_keys_text(const core::KeyTable& keys, std::string_view section);

/// The section of a model, which the file must have: "missing section [NAME] (KEYS)" otherwise.
[[nodiscard]] const toml::table& required_section(const toml::table& root,
                                                  const std::filesystem::path& file,
                                                  const core::KeyTable& keys,
                                                  const std::string& name);

/// A reader for section NAME of the file through the model's declarations.
[[nodiscard]] core::DeclaredReader section_reader(const core::KeyTable& keys,
                                                  const toml::table& section,
                                                  const std::filesystem::path& file,
                                                  const std::string& name);

/// docs/material-reference.md as Markdown (printed by sphield-gen-docs material-reference).
[[nodiscard]] std::string material_reference_markdown();

}  // namespace sphield::solver
