#pragma once
// The generated references of the user guide (docs/case-reference.md, study-reference.md,
// material-reference.md): Markdown tables written from a KeyTable (core/parameters.hpp), so the
// guide lists exactly the keys, types, units, defaults and ranges the readers use. Each page's
// prose is written beside its declarations; sphield-gen-docs prints the pages and tests/docs
// checks the committed files against them.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/parameters.hpp"

namespace sphield::core {

/// How the sections of one KeyTable are written.
struct ReferenceLayout {
  int heading_level = 2;       // "##" per section
  std::string heading_suffix;  // after "[section]" in each heading, e.g. " (metal_damage)"
  bool sections_table = true;  // first a table of the sections themselves
  std::string sections_heading = "Sections";
  /// A paragraph written after the description of a section (by section path).
  std::map<std::string, std::string, std::less<>> section_notes;
};

/// "| key | type | unit | default | range | description |" and one row per key.
[[nodiscard]] std::string key_table(const std::vector<const KeyDeclaration*>& keys);
/// The sections of keys, each as a heading, its description and the table of its keys (a key
/// belongs to the innermost declared section whose key prefix it starts with).
[[nodiscard]] std::string section_tables(const KeyTable& keys, const ReferenceLayout& layout);
/// Every quantity kind with its SI unit and the spellings accepted (case, study and material
/// files share the one parser).
[[nodiscard]] std::string units_table();

}  // namespace sphield::core
