#pragma once
// One way to declare and read the keys of a user file: case files (core/case_keys.cpp), study
// files (studies/study_keys.cpp) and material files (solver/materials/material_keys.cpp).
//
// Each key is declared once, in a KeyTable, with its unit kind, type, default, allowed range and
// description. A DeclaredReader reads one TOML table through those declarations: it rejects at
// once every key the table's section does not declare (naming the closest declared one), takes
// the kind, default and range of each key it reads from its declaration, and reports every
// problem as the one-line InputError "FILE:LINE: key 'K' = 'V': REASON". The user guide's
// references (docs/case-reference.md, study-reference.md, material-reference.md) are generated
// from the same tables (core/key_reference.hpp), so reader and guide cannot disagree.
//
// Paths: "SECTION.KEY", e.g. "projectile.diameter", "study.bisection.relative_tolerance",
// "damage.nucleation_rate"; the keys of each [[layer]] table are "layer[].KEY". A section is
// itself declared (type "table" or "array of tables") in its parent's section ("" for the root).
#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/toml_reader.hpp"
#include "core/units.hpp"

namespace sphield::core {

/// One declared key, for the reader, --help, the user guide and the guide-vs-reader tests.
struct KeyDeclaration {
  std::string path;   // "projectile.diameter", "layer[].thickness"
  QuantityKind kind;  // dimensionless for strings, bools, numbers and integers
  std::string type;   // "quantity" | "string" | "bool" | "integer" | "number" | "table" |
                      // "array of tables", or a type a reader reads by hand ("quantity list")
  std::string default_value;  // "" when required (or required only with some other setting,
                              // as the description says); "{}" for an optional section;
                              // may name a rule: "case.spacing", "square (2-D), cubic (3-D)"
  std::string range;          // "> 0", ">= 0", "[1.0, 2.5]", "[0 deg, 90 deg)" or, for strings, the
                              // choices "planar|axisymmetric|3d"; "" when free
  std::string description;
};

/// The declared keys of one kind of file (its sections included), looked up by path.
class KeyTable {
 public:
  /// file_kind names the file in the messages about a misdeclared key ("case", "study").
  KeyTable(std::string file_kind, std::vector<KeyDeclaration> keys);

  [[nodiscard]] const std::vector<KeyDeclaration>& keys() const { return keys_; }
  [[nodiscard]] const std::string& file_kind() const { return file_kind_; }
  /// The declaration of path, or nullptr.
  [[nodiscard]] const KeyDeclaration* find(std::string_view path) const;
  /// The declaration of path; std::logic_error (a programming error) when there is none.
  [[nodiscard]] const KeyDeclaration& at(std::string_view path) const;
  /// The keys declared directly in section ("" the root, "layer[]" the layers' keys).
  [[nodiscard]] std::vector<const KeyDeclaration*> in_section(std::string_view section) const;

 private:
  std::string file_kind_;
  std::vector<KeyDeclaration> keys_;
};

/// "study.bisection" for "study.bisection.max_runs"; "" for a root key.
[[nodiscard]] std::string_view section_of(std::string_view path);
/// "max_runs" for "study.bisection.max_runs".
[[nodiscard]] std::string leaf_of(std::string_view path);
/// Whether the declaration is a section (a table or an array of tables).
[[nodiscard]] bool is_section(const KeyDeclaration& key);
/// The path prefix of a section's keys: "case." for "case", "layer[]." for the layers.
[[nodiscard]] std::string key_prefix(const KeyDeclaration& section);
/// The choices of a string key ("a|b|c" -> {a, b, c}).
[[nodiscard]] std::vector<std::string> choices_of(const KeyDeclaration& key);

/// A bound in a range text: a plain number (SI) or a quantity of the key's kind ("90 deg").
[[nodiscard]] double parse_bound(std::string_view text, QuantityKind kind);

/// The values a declared range admits: "> 0", ">= 0", "< x", "<= x", "[a, b]", "(a, b]", ...
struct Interval {
  std::optional<double> lo, hi;
  bool lo_open = false;
  bool hi_open = false;
  [[nodiscard]] bool contains(double v) const;
};
/// The interval of a numeric key's range; std::logic_error for an unreadable range text.
[[nodiscard]] Interval parse_range(const KeyDeclaration& key);
/// "must be > 0", "must be in [1e-4, 1]": the reason given for a value outside the range.
[[nodiscard]] std::string range_reason(const KeyDeclaration& key);

/// Reads one table of a file through the declarations of its section (see the top of the file).
class DeclaredReader {
 public:
  /// message_prefix names the table in messages ("layer[2]", "study.bisection"); section names
  /// its declarations ("layer[]"). Throws for the first key of the table that the section does
  /// not declare.
  DeclaredReader(const KeyTable& keys, const toml::table& table, const std::filesystem::path& file,
                 const std::string& message_prefix, std::string section);

  /// A quantity of the declared kind; the declared default unless computed_default is given;
  /// checked against the declared range unless check_range is false.
  double quantity(const std::string& name, std::optional<double> computed_default = {},
                  bool check_range = true);
  double number(const std::string& name, bool check_range = true);
  long long integer(const std::string& name, bool check_range = true);
  bool boolean(const std::string& name);
  /// A free string, or one of the declared choices.
  std::string string(const std::string& name, std::optional<std::string> computed_default = {});
  /// A sub-table (nullptr when absent); required unless declared with a default ("{}"), or as
  /// the caller says.
  const toml::table* table(const std::string& name, std::optional<bool> required = {});
  std::vector<const toml::table*> table_array(const std::string& name);

  /// The declaration of name (a key of this reader's section).
  [[nodiscard]] const KeyDeclaration& declaration(const std::string& name) const;
  /// The declaration of name, which must be declared with type.
  [[nodiscard]] const KeyDeclaration& declared(const std::string& name,
                                               std::string_view type) const;
  /// Fails on name when value is outside its declared range.
  void check_range(const std::string& name, double value) const;
  /// Fails on name, when the table has it, unless used: "only used with WHERE".
  void reject_unless(const std::string& name, bool used, const std::string& where) const;

  [[nodiscard]] bool has(const std::string& name) const { return reader_.has(name); }
  [[noreturn]] void fail(const std::string& name, const std::string& reason) const {
    reader_.fail(name, reason);
  }
  /// The underlying reader, for keys a caller reads by hand (lists); every declared key of the
  /// section is already allowed there.
  [[nodiscard]] TableReader& raw() { return reader_; }
  [[nodiscard]] const std::filesystem::path& file() const { return reader_.file(); }
  [[nodiscard]] std::string path_of(const std::string& name) const { return reader_.path_of(name); }

 private:
  void check(const KeyDeclaration& key, double value) const;

  const KeyTable& keys_;
  TableReader reader_;
  std::string section_;
};

}  // namespace sphield::core
