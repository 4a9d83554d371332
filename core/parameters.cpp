// Declared keys and the reader that takes kinds, defaults and ranges from them (parameters.hpp).
#include "core/parameters.hpp"

#include <charconv>
#include <stdexcept>
#include <utility>

namespace sphield::core {
namespace {

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(blanks) - first + 1);
}

Interval parse_comparison(std::string_view range, QuantityKind kind) {
  Interval interval;
  const bool or_equal = range.size() > 1 && range[1] == '=';
  const double bound = parse_bound(range.substr(or_equal ? 2 : 1), kind);
  if (range[0] == '>') {
    interval.lo = bound;
    interval.lo_open = !or_equal;
  } else {
    interval.hi = bound;
    interval.hi_open = !or_equal;
  }
  return interval;
}

}  // namespace

// ---- Declarations ----------------------------------------------------------------------------

KeyTable::KeyTable(std::string file_kind, std::vector<KeyDeclaration> keys)
    : file_kind_(std::move(file_kind)), keys_(std::move(keys)) {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (keys_[i].path == keys_[j].path) {
        throw std::logic_error(file_kind_ + " key '" + keys_[i].path + "' is declared twice");
      }
    }
  }
}

const KeyDeclaration* KeyTable::find(std::string_view path) const {
  for (const auto& key : keys_) {
    if (key.path == path) return &key;
  }
  return nullptr;
}

const KeyDeclaration& KeyTable::at(std::string_view path) const {
  if (const KeyDeclaration* key = find(path)) return *key;
  throw std::logic_error(file_kind_ + " key '" + std::string(path) + "' is not declared");
}

std::vector<const KeyDeclaration*> KeyTable::in_section(std::string_view section) const {
  std::vector<const KeyDeclaration*> out;
  for (const auto& key : keys_) {
    if (section_of(key.path) == section) out.push_back(&key);
  }
  return out;
}

std::string_view section_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? std::string_view{} : path.substr(0, dot);
}

std::string leaf_of(std::string_view path) {
  const auto dot = path.rfind('.');
  return std::string(dot == std::string_view::npos ? path : path.substr(dot + 1));
}

bool is_section(const KeyDeclaration& key) {
  return key.type == "table" || key.type == "array of tables";
}

std::string key_prefix(const KeyDeclaration& section) {
  std::string out = section.path;
  out.append(section.type == "array of tables" ? "[]." : ".");
  return out;
}

std::vector<std::string> choices_of(const KeyDeclaration& key) {
  std::vector<std::string> choices;
  std::string_view rest = key.range;
  while (!rest.empty()) {
    const auto bar = rest.find('|');
    choices.emplace_back(rest.substr(0, bar));
    rest = bar == std::string_view::npos ? std::string_view{} : rest.substr(bar + 1);
  }
  return choices;
}

// ---- Ranges ----------------------------------------------------------------------------------

double parse_bound(std::string_view text, QuantityKind kind) {
  text = trim(text);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc{} && end == text.data() + text.size()) return value;
  return parse_quantity(text, kind);
}

bool Interval::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

Interval parse_range(const KeyDeclaration& key) {
  const std::string_view range = trim(key.range);
  if (range.empty()) return {};
  if (range.front() == '>' || range.front() == '<') return parse_comparison(range, key.kind);
  const auto comma = range.find(',');
  const bool bracketed = (range.front() == '[' || range.front() == '(') &&
                         (range.back() == ']' || range.back() == ')');
  if (!bracketed || comma == std::string_view::npos) {
    throw std::logic_error("key '" + key.path + "': unreadable range '" + key.range + "'");
  }
  Interval interval;
  interval.lo = parse_bound(range.substr(1, comma - 1), key.kind);
  interval.hi = parse_bound(range.substr(comma + 1, range.size() - comma - 2), key.kind);
  interval.lo_open = range.front() == '(';
  interval.hi_open = range.back() == ')';
  return interval;
}

std::string range_reason(const KeyDeclaration& key) {
  const bool comparison = key.range.front() == '>' || key.range.front() == '<';
  return (comparison ? "must be " : "must be in ") + key.range;
}

// ---- The reader ------------------------------------------------------------------------------

DeclaredReader::DeclaredReader(const KeyTable& keys, const toml::table& table,
                               const std::filesystem::path& file, const std::string& message_prefix,
                               std::string section)
    : keys_(keys), reader_(table, file, message_prefix), section_(std::move(section)) {
  // Keys not declared for the section are rejected at once, so a misspelt key is reported as
  // unknown rather than as the missing key it was meant to be.
  for (const KeyDeclaration* key : keys_.in_section(section_)) reader_.allow(leaf_of(key->path));
  reader_.finish();
}

double DeclaredReader::quantity(const std::string& name, std::optional<double> computed_default,
                                bool check_range) {
  const KeyDeclaration& key = declared(name, "quantity");
  if (!computed_default && !key.default_value.empty()) {
    computed_default = parse_quantity(key.default_value, key.kind);
  }
  const double value = reader_.quantity(name, key.kind, computed_default);
  if (check_range) check(key, value);
  return value;
}

double DeclaredReader::number(const std::string& name, bool check_range) {
  const KeyDeclaration& key = declared(name, "number");
  std::optional<double> fallback;
  if (!key.default_value.empty()) fallback = parse_bound(key.default_value, key.kind);
  const double value = reader_.number(name, fallback);
  if (check_range) check(key, value);
  return value;
}

long long DeclaredReader::integer(const std::string& name, bool check_range) {
  const KeyDeclaration& key = declared(name, "integer");
  std::optional<long long> fallback;
  if (!key.default_value.empty()) fallback = std::stoll(key.default_value);
  const long long value = reader_.integer(name, fallback);
  if (check_range) check(key, static_cast<double>(value));
  return value;
}

bool DeclaredReader::boolean(const std::string& name) {
  const KeyDeclaration& key = declared(name, "bool");
  std::optional<bool> fallback;
  if (!key.default_value.empty()) fallback = key.default_value == "true";
  return reader_.boolean(name, fallback);
}

std::string DeclaredReader::string(const std::string& name,
                                   std::optional<std::string> computed_default) {
  const KeyDeclaration& key = declared(name, "string");
  if (!computed_default && !key.default_value.empty()) computed_default = key.default_value;
  if (key.range.empty()) return reader_.string(name, computed_default);
  return reader_.choice(name, choices_of(key), computed_default);
}

const toml::table* DeclaredReader::table(const std::string& name, std::optional<bool> required) {
  const KeyDeclaration& key = declared(name, "table");
  return reader_.table(name, required.value_or(key.default_value.empty()));
}

std::vector<const toml::table*> DeclaredReader::table_array(const std::string& name) {
  return reader_.table_array(name, declared(name, "array of tables").default_value.empty());
}

const KeyDeclaration& DeclaredReader::declaration(const std::string& name) const {
  return keys_.at(section_.empty() ? name : section_ + "." + name);
}

const KeyDeclaration& DeclaredReader::declared(const std::string& name,
                                               std::string_view type) const {
  const KeyDeclaration& key = declaration(name);
  if (key.type != type) {
    throw std::logic_error(keys_.file_kind() + " key '" + key.path + "' is declared as " +
                           key.type + ", read as " + std::string(type));
  }
  return key;
}

void DeclaredReader::check_range(const std::string& name, double value) const {
  check(declaration(name), value);
}

void DeclaredReader::reject_unless(const std::string& name, bool used,
                                   const std::string& where) const {
  if (!used && reader_.has(name)) reader_.fail(name, "only used with " + where);
}

void DeclaredReader::check(const KeyDeclaration& key, double value) const {
  if (!key.range.empty() && !parse_range(key).contains(value)) {
    reader_.fail(leaf_of(key.path), range_reason(key));
  }
}

}  // namespace sphield::core
