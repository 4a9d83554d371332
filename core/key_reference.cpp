// Markdown reference tables from declared keys (see key_reference.hpp).
#include "core/key_reference.hpp"

#include <fmt/format.h>

namespace sphield::core {
namespace {

// A Markdown table cell: '|' would end the cell.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(std::string_view text) {
  if (text.empty()) return "";
  std::string out = "`";
  out += cell(text);
  out += '`';
  return out;
}

std::string heading(const KeyDeclaration& section) {
  const bool array = section.type == "array of tables";
  std::string out = array ? "[[" : "[";
  out.append(section.path).append(array ? "]]" : "]");
  return out;
}

bool has_unit(const KeyDeclaration& key) {
  return key.kind != QuantityKind::dimensionless && !is_section(key);
}

std::string unit_text(const KeyDeclaration& key) {
  if (!has_unit(key)) return "";
  return fmt::format("{} ({})", to_string(key.kind), si_unit(key.kind));
}

// Sections: "required", "optional" ("{}"), or the rule the declaration names.
std::string default_text(const KeyDeclaration& key) {
  if (is_section(key)) {
    if (key.default_value.empty()) return "required";
    return key.default_value == "{}" ? "optional" : cell(key.default_value);
  }
  return key.default_value.empty() ? "*none*" : code(key.default_value);
}

// Choices of a string key as `a`, `b`; a numeric range as written in the declaration.
std::string range_text(const KeyDeclaration& key) {
  if (key.type != "string") return code(key.range);
  std::string out;
  for (const auto& choice : choices_of(key)) out += (out.empty() ? "" : ", ") + code(choice);
  return out;
}

// The innermost section whose key prefix path starts with (nullptr: the root).
const KeyDeclaration* owner_of(const KeyTable& keys, const KeyDeclaration& key) {
  const KeyDeclaration* owner = nullptr;
  for (const auto& section : keys.keys()) {
    if (!is_section(section) || &section == &key) continue;
    const std::string prefix = key_prefix(section);
    if (key.path.starts_with(prefix) &&
        (owner == nullptr || prefix.size() > key_prefix(*owner).size())) {
      owner = &section;
    }
  }
  return owner;
}

}  // namespace

std::string key_table(const std::vector<const KeyDeclaration*>& keys) {
  std::string out =
      "| key | type | unit | default | range | description |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const KeyDeclaration* key : keys) {
    out +=
        fmt::format("| {} | {} | {} | {} | {} | {} |\n", code(key->path), key->type,
                    unit_text(*key), default_text(*key), range_text(*key), cell(key->description));
  }
  return out;
}

std::string section_tables(const KeyTable& keys, const ReferenceLayout& layout) {
  std::vector<const KeyDeclaration*> sections;
  for (const auto& key : keys.keys()) {
    if (is_section(key)) sections.push_back(&key);
  }
  const std::string hashes(static_cast<std::size_t>(layout.heading_level), '#');
  std::string out;
  if (layout.sections_table) {
    out += fmt::format("{} {}\n\n{}", hashes, layout.sections_heading, key_table(sections));
  }
  for (const KeyDeclaration* section : sections) {
    std::vector<const KeyDeclaration*> members;
    for (const auto& key : keys.keys()) {
      if (!is_section(key) && owner_of(keys, key) == section) members.push_back(&key);
    }
    // A section whose default names a rule says it in its description.
    const std::string& rule = section->default_value;
    const std::string presence = rule.empty()   ? " The table is required."
                                 : rule == "{}" ? " The table may be left out."
                                                : "";
    out += fmt::format("{}{} {}{}\n\n{}{}\n\n", out.empty() || out.ends_with("\n\n") ? "" : "\n",
                       hashes, heading(*section), layout.heading_suffix, section->description,
                       presence);
    if (const auto note = layout.section_notes.find(section->path);
        note != layout.section_notes.end()) {
      out += note->second + "\n\n";
    }
    if (!members.empty()) out += key_table(members);
  }
  return out;
}

std::string units_table() {
  std::string out = "| kind | SI unit | spellings accepted |\n| --- | --- | --- |\n";
  for (const QuantityKind kind : dimensional_kinds()) {
    std::string spellings;
    for (const auto unit : allowed_units(kind)) {
      spellings += (spellings.empty() ? "" : ", ") + code(unit);
    }
    out += fmt::format("| {} | {} | {} |\n", to_string(kind), code(si_unit(kind)), spellings);
  }
  return out;
}

}  // namespace sphield::core
