#pragma once
// Strict, unit-aware reading of one TOML table (case, study and material files all use it).
// Each get_*() declares one key; finish() rejects every key that was not declared, naming the
// file, the key's full path and its line. Errors are InputError with one line:
//   "cases/seed.toml:12: key 'layer[2].thickness' = '-1 mm': must be > 0"
#include <toml++/toml.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/input_error.hpp"
#include "core/units.hpp"

namespace sphield::core {

class TableReader {
 public:
  /// prefix is the table's path for messages ("" for the root, "projectile", "layer[1]").
  TableReader(const toml::table& table, std::filesystem::path file, std::string prefix);

  /// A quantity with a unit ("2.5 mm"); plain numbers are accepted only for dimensionless kinds.
  /// Missing and no default -> error "missing required key".
  double quantity(const std::string& key, QuantityKind kind, std::optional<double> default_si = {});
  double number(const std::string& key, std::optional<double> default_value = {});
  long long integer(const std::string& key, std::optional<long long> default_value = {});
  bool boolean(const std::string& key, std::optional<bool> default_value = {});
  std::string string(const std::string& key, std::optional<std::string> default_value = {});
  /// A string that must be one of choices.
  std::string choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::string> default_value = {});
  /// Sub-table (or nullptr if absent and optional); marks the key as known.
  const toml::table* table(const std::string& key, bool required = false);
  /// Array of tables ([[layer]]); marks the key as known. Empty if absent and optional.
  std::vector<const toml::table*> table_array(const std::string& key, bool required = false);
  /// Marks a key as known without reading it (e.g. free-text "source", "notes").
  void allow(const std::string& key);
  bool has(const std::string& key) const;

  /// Range checks on a value just read, with the same message shape.
  void require_positive(const std::string& key, double value) const;                     // > 0
  void require_non_negative(const std::string& key, double value) const;                 // >= 0
  void require_range(const std::string& key, double value, double lo, double hi) const;  // [lo, hi]

  /// Throws for the first key present in the table but not declared.
  void finish() const;

  /// Builds the error text for key (with its line and value) and throws InputError.
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] std::string path_of(const std::string& key) const;

 private:
  const toml::table& table_;
  std::filesystem::path file_;
  std::string prefix_;
  std::set<std::string> known_;
};

/// Limits on TOML input, checked on the raw text before toml++ parses it: toml++ builds and
/// frees nested tables recursively, so a key or header with tens of thousands of dotted parts
/// ("[a.a.a...]", "a.a.a... = 1") or a very deep value overflows the stack.
inline constexpr std::size_t max_toml_bytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr int max_toml_depth = 64;                            // nested tables and arrays

/// Throws InputError "SOURCE:LINE: TOML nested deeper than 64 ..." or "SOURCE: TOML text of N
/// bytes is larger than 1 MiB" when text breaks the limits above. Depth counts, outside strings
/// and comments, each part of a header's or key's dotted name and each open '[' / '{' of a
/// value ("[[layer]]" is one level, like "[layer]"); it is never lower than toml++'s own depth.
void check_toml_limits(std::string_view text, const std::filesystem::path& source);

/// Parses a TOML file; a syntax error becomes InputError "FILE:LINE: TOML syntax error: ...".
/// A missing or unreadable file is an InputError "FILE: cannot read ..."; a file beyond the
/// limits above an InputError naming it.
[[nodiscard]] toml::table parse_toml_file(const std::filesystem::path& file);
/// The same for TOML text; source names the file in messages and in the nodes' source().
[[nodiscard]] toml::table parse_toml_text(const std::string& text,
                                          const std::filesystem::path& source);
/// Applies one "KEY=VALUE" override to a parsed table (KEY dotted; array elements by index,
/// 1-based, e.g. "layer.2.thickness"). VALUE is parsed as TOML, else taken as a bare string.
/// Throws InputError naming "--set" and the override if KEY's parent does not exist.
/// The inserted value's source() path is "--set KEY=VALUE", so TableReader messages about it
/// read "FILE (--set KEY=VALUE): key 'KEY' = 'VALUE': REASON" instead of naming a line.
void apply_override(toml::table& root, const std::string& assignment,
                    const std::filesystem::path& file);

}  // namespace sphield::core
