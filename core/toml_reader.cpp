// Strict, unit-aware TOML table reading and --set overrides (see toml_reader.hpp).
#include "core/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <utility>

namespace sphield::core {
namespace {

constexpr std::string_view override_source_prefix = "--set ";

// The value as it would read in a message: strings unquoted, tables elided, one line.
std::string value_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  if (node.is_table()) return "{...}";
  if (const auto* f = node.as_floating_point()) {  // shortest round-trip form: 0.3, not 0.2999...
    std::string text = fmt::format("{}", f->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  std::ostringstream out;
  node.visit([&out](const auto& n) { out << n; });
  std::string text = out.str();
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

bool is_override(const toml::source_region& source) {
  return source.path && source.path->starts_with(override_source_prefix);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

std::string join(const std::set<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

// "unknown key; did you mean 'thickness'? (known here: ...)".
std::string unknown_key_reason(const std::string& key, const std::set<std::string>& known) {
  std::string reason = "unknown key";
  const auto closest = std::min_element(
      known.begin(), known.end(),
      [&](const auto& a, const auto& b) { return edit_distance(key, a) < edit_distance(key, b); });
  if (closest != known.end() && edit_distance(key, *closest) <= 2) {
    reason += "; did you mean '" + *closest + "'?";
  }
  if (!known.empty()) reason += " (known here: " + join(known) + ")";
  return reason;
}

std::string_view trim(std::string_view text) {
  constexpr std::string_view blanks = " \t\r\n";
  const auto first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

// A TOML basic string literal for arbitrary text.
std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// VALUE of an override as a TOML node: TOML if it parses as one value, else a bare string.
// Parsed with source path "--set ASSIGNMENT" so messages can say where it came from.
toml::table override_value(std::string_view value, const std::string& assignment) {
  const std::string source = std::string(override_source_prefix) + assignment;
  try {
    toml::table parsed = toml::parse("v = " + std::string(value), source);
    if (parsed.size() == 1 && parsed.contains("v")) return parsed;
  } catch (const toml::parse_error&) {
    // not a TOML value: taken as a bare string below
  }
  return toml::parse("v = " + quoted(value), source);
}

std::vector<std::string> split_key(std::string_view key) {
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    segments.emplace_back(
        trim(key.substr(start, dot == std::string_view::npos ? dot : dot - start)));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return segments;
}

// 1-based index into an array of n elements, or 0 if segment is not one.
std::size_t array_index(const std::string& segment, std::size_t n) {
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(segment.data(), segment.data() + segment.size(), index);
  if (error != std::errc{} || end != segment.data() + segment.size() || index < 1 || index > n) {
    return 0;
  }
  return index;
}

// ---- Limits on the raw text (see check_toml_limits) ------------------------------------------

// The deepest nesting of text and the line where it first passes max_toml_depth (0: never).
// Depth = the open table header's dotted parts + the dotted parts of the keys being defined at
// each open level + the open '[' / '{' of the value. Strings and comments are skipped.
class NestingScan {
 public:
  explicit NestingScan(std::string_view text) : text_(text) {}

  std::size_t first_line_too_deep() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        newline();
      } else if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') ++i_;
        continue;
      } else if (c == '"' || c == '\'') {
        if (in_key_) start_key_part();
        skip_string(c);
        continue;
      } else if (in_key_) {
        key_character(c);
      } else {
        value_character(c);
      }
      if (depth() > max_toml_depth) return line_;
      ++i_;
    }
    return 0;
  }

 private:
  [[nodiscard]] int depth() const {
    int sum = header_ + static_cast<int>(open_.size());
    for (const int parts : key_parts_) sum += parts;
    return sum;
  }

  void newline() {
    ++line_;
    if (open_.empty()) {  // a new statement (arrays may span lines)
      in_key_ = true;
      key_parts_.front() = 0;
    }
  }

  void start_key_part() {
    if (key_parts_.back() == 0) key_parts_.back() = 1;
  }

  void key_character(char c) {
    if (c == '[' && open_.empty() && key_parts_.front() == 0) {
      header();
    } else if (c == '.') {
      ++key_parts_.back();
    } else if (c == '=') {
      in_key_ = false;
    } else if (c == '}') {
      close();
    } else if (c != ' ' && c != '\t' && c != '\r' && c != ',') {
      start_key_part();
    }
  }

  void value_character(char c) {
    if (c == '[' || c == '{') {
      open_.push_back(c);
      key_parts_.push_back(0);
      in_key_ = c == '{';
    } else if (c == ']' || c == '}') {
      close();
    } else if (c == ',' && !open_.empty() && open_.back() == '{') {
      in_key_ = true;
      key_parts_.back() = 0;
    }
  }

  void close() {
    if (open_.empty()) return;  // unbalanced: toml++ reports it
    open_.pop_back();
    key_parts_.pop_back();
    in_key_ = false;
  }

  // "[a.b]" or "[[a.b]]": its dotted parts are the depth of the keys below it.
  void header() {
    header_ = 1;
    key_parts_.front() = 0;
    ++i_;
    while (i_ < text_.size() && text_[i_] != ']' && text_[i_] != '\n') {
      const char c = text_[i_];
      if (c == '"' || c == '\'') {
        skip_string(c);
        continue;
      }
      if (c == '.') ++header_;
      if (header_ > max_toml_depth) return;
      ++i_;
    }
  }

  // Skips a basic or literal string, single- or multi-line, from its opening quote.
  void skip_string(char quote) {
    const bool triple = text_.substr(i_, 3) == std::string(3, quote);
    i_ += triple ? 3 : 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        if (!triple) return;  // unterminated: toml++ reports it
        ++line_;
      } else if (c == '\\' && quote == '"') {
        ++i_;
        if (i_ < text_.size() && text_[i_] == '\n') ++line_;
      } else if (c == quote && (!triple || text_.substr(i_, 3) == std::string(3, quote))) {
        i_ += triple ? 3 : 1;
        return;
      }
      ++i_;
    }
  }

  std::string_view text_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  bool in_key_ = true;
  int header_ = 0;
  std::vector<char> open_;         // the open '[' and '{' of the value
  std::vector<int> key_parts_{0};  // dotted parts of the key at the top level and each open one
};

// Why text breaks the limits ("" if it does not); line set to where, or 0.
std::string toml_limit_problem(std::string_view text, std::size_t& line) {
  line = 0;
  if (text.size() > max_toml_bytes) {
    return fmt::format("TOML text of {} bytes is larger than the limit of {} bytes (1 MiB)",
                       text.size(), max_toml_bytes);
  }
  line = NestingScan(text).first_line_too_deep();
  if (line == 0) return {};
  return fmt::format(
      "TOML nested deeper than {} levels (dotted key and header parts, arrays and "
      "inline tables); flatten it",
      max_toml_depth);
}

class OverrideTarget {
 public:
  OverrideTarget(const std::string& assignment, const std::filesystem::path& file)
      : assignment_(assignment), file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(
        input_error_text(file_.string(), 0, "", "", "--set '" + assignment_ + "': " + reason));
  }

  // The node segment names inside parent (a table or an array of tables); path names parent.
  toml::node* child(toml::node& parent, const std::string& segment, const std::string& path) const {
    if (auto* table = parent.as_table()) {
      toml::node* found = table->get(segment);
      if (found == nullptr) {
        fail("no table '" + (path.empty() ? segment : path + "." + segment) + "' in the file");
      }
      return found;
    }
    if (auto* array = parent.as_array()) return array->get(index_in(*array, segment, path) - 1);
    fail("'" + path + "' is a value, not a table");
  }

  std::size_t index_in(const toml::array& array, const std::string& segment,
                       const std::string& path) const {
    const std::size_t index = array_index(segment, array.size());
    if (index == 0) {
      fail(fmt::format("'{}' has {} element(s); index them from 1, e.g. {}.1", path, array.size(),
                       path));
    }
    return index;
  }

 private:
  std::string assignment_;
  std::filesystem::path file_;
};

}  // namespace

TableReader::TableReader(const toml::table& table, std::filesystem::path file, std::string prefix)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string TableReader::path_of(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

bool TableReader::has(const std::string& key) const { return table_.contains(key); }

void TableReader::allow(const std::string& key) { known_.insert(key); }

void TableReader::fail(const std::string& key, const std::string& reason) const {
  const toml::node* node = table_.get(key);
  const toml::source_region& source = node != nullptr ? node->source() : table_.source();
  std::string location = file_.string();
  int line = static_cast<int>(source.begin.line);
  if (is_override(source)) {
    location += " (" + *source.path + ")";
    line = 0;
  }
  throw InputError(input_error_text(location, line, path_of(key),
                                    node != nullptr ? value_text(*node) : "", reason));
}

double TableReader::quantity(const std::string& key, QuantityKind kind,
                             std::optional<double> default_si) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (default_si) return *default_si;
    fail(key, "missing required key");
  }
  const bool is_text = node->is_string();
  if (!is_text && !node->is_number()) {
    fail(key, "expected a " + std::string(to_string(kind)) + " such as \"2.5 mm\"");
  }
  if (!is_text && kind == QuantityKind::dimensionless) return number(key);
  try {
    // A plain TOML number for a dimensional kind goes through the parser to name the units.
    return parse_quantity(value_text(*node), kind);
  } catch (const std::invalid_argument& error) {
    fail(key, is_text ? error.what()
                      : std::string(error.what()) + " (write it as a string: \"<number> <unit>\")");
  }
}

double TableReader::number(const std::string& key, std::optional<double> default_value) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (default_value) return *default_value;
    fail(key, "missing required key");
  }
  if (!node->is_number()) fail(key, "expected a number");
  const double value = node->value<double>().value();
  if (!std::isfinite(value)) fail(key, "must be a finite number");
  return value;
}

long long TableReader::integer(const std::string& key, std::optional<long long> default_value) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (default_value) return *default_value;
    fail(key, "missing required key");
  }
  if (!node->is_integer()) fail(key, "expected an integer");
  return node->as_integer()->get();
}

bool TableReader::boolean(const std::string& key, std::optional<bool> default_value) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (default_value) return *default_value;
    fail(key, "missing required key");
  }
  if (!node->is_boolean()) fail(key, "expected true or false");
  return node->as_boolean()->get();
}

std::string TableReader::string(const std::string& key, std::optional<std::string> default_value) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (default_value) return *default_value;
    fail(key, "missing required key");
  }
  if (!node->is_string()) fail(key, "expected a string");
  return node->as_string()->get();
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& choices,
                                std::optional<std::string> default_value) {
  const std::string value = string(key, std::move(default_value));
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    fail(key, "must be one of " + fmt::format("{}", fmt::join(choices, ", ")));
  }
  return value;
}

const toml::table* TableReader::table(const std::string& key, bool required) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr) {
    if (required) fail(key, "missing required table [" + path_of(key) + "]");
    return nullptr;
  }
  if (!node->is_table()) fail(key, "expected a table [" + path_of(key) + "]");
  return node->as_table();
}

std::vector<const toml::table*> TableReader::table_array(const std::string& key, bool required) {
  known_.insert(key);
  const toml::node* node = table_.get(key);
  const std::string expected = "[[" + path_of(key) + "]]";
  if (node == nullptr) {
    if (required) fail(key, "missing required array of tables " + expected);
    return {};
  }
  if (!node->is_array_of_tables()) fail(key, "expected an array of tables " + expected);
  std::vector<const toml::table*> tables;
  for (const auto& element : *node->as_array()) tables.push_back(element.as_table());
  if (tables.empty() && required) fail(key, "needs at least one " + expected);
  return tables;
}

void TableReader::require_positive(const std::string& key, double value) const {
  if (!(value > 0.0)) fail(key, "must be > 0");
}

void TableReader::require_non_negative(const std::string& key, double value) const {
  if (!(value >= 0.0)) fail(key, "must be >= 0");
}

void TableReader::require_range(const std::string& key, double value, double lo, double hi) const {
  if (!(value >= lo && value <= hi)) fail(key, fmt::format("must be in [{:g}, {:g}]", lo, hi));
}

void TableReader::finish() const {
  // Report the unknown key that comes first in the file; overrides (line 0) last.
  std::optional<std::string> first;
  auto order = [](const toml::node& node) {
    const auto line = node.source().begin.line;
    return line == 0 ? std::numeric_limits<toml::source_index>::max() : line;
  };
  for (const auto& [key, node] : table_) {
    std::string name(key.str());
    if (known_.contains(name)) continue;
    if (!first || order(node) < order(*table_.get(*first))) first = std::move(name);
  }
  if (first) fail(*first, unknown_key_reason(*first, known_));
}

void check_toml_limits(std::string_view text, const std::filesystem::path& source) {
  std::size_t line = 0;
  const std::string problem = toml_limit_problem(text, line);
  if (!problem.empty()) {
    throw InputError(input_error_text(source.string(), static_cast<int>(line), "", "", problem));
  }
}

toml::table parse_toml_text(const std::string& text, const std::filesystem::path& source) {
  check_toml_limits(text, source);
  try {
    return toml::parse(text, source.string());
  } catch (const toml::parse_error& error) {
    throw InputError(input_error_text(source.string(), static_cast<int>(error.source().begin.line),
                                      "", "",
                                      "TOML syntax error: " + std::string(error.description())));
  }
}

toml::table parse_toml_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(input_error_text(file.string(), 0, "", "",
                                      std::filesystem::exists(file, ec)
                                          ? "cannot read: not a regular file"
                                          : "cannot read: no such file"));
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_toml_bytes) {
    throw InputError(input_error_text(
        file.string(), 0, "", "",
        fmt::format("file of {} bytes is larger than the TOML limit of {} bytes (1 MiB)", size,
                    max_toml_bytes)));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw InputError(input_error_text(file.string(), 0, "", "", "cannot read: I/O error"));
  }
  const std::string text = content.str();
  check_toml_limits(text, file);
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& error) {
    throw InputError(input_error_text(file.string(), static_cast<int>(error.source().begin.line),
                                      "", "",
                                      "TOML syntax error: " + std::string(error.description())));
  }
}

void apply_override(toml::table& root, const std::string& assignment,
                    const std::filesystem::path& file) {
  const OverrideTarget target(assignment, file);
  const auto equals = assignment.find('=');
  if (equals == std::string::npos) target.fail("expected KEY=VALUE");
  const std::vector<std::string> segments =
      split_key(trim(std::string_view(assignment).substr(0, equals)));
  for (const auto& segment : segments) {
    if (segment.empty()) target.fail("empty key segment; write e.g. projectile.diameter=\"4 mm\"");
  }
  const std::string_view value_part = trim(std::string_view(assignment).substr(equals + 1));
  std::size_t line = 0;  // the value is parsed as "v = VALUE" (override_value)
  if (const std::string problem = toml_limit_problem("v = " + std::string(value_part), line);
      !problem.empty()) {
    target.fail(problem);
  }
  toml::table value = override_value(value_part, assignment);

  toml::node* parent = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    parent = target.child(*parent, segments[i], path);
    path += (path.empty() ? "" : ".") + segments[i];
  }
  const std::string& leaf = segments.back();
  if (auto* table = parent->as_table()) {
    table->insert_or_assign(leaf, std::move(*value.get("v")));
  } else if (auto* array = parent->as_array()) {
    const std::size_t index = target.index_in(*array, leaf, path);
    array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(index - 1),
                   std::move(*value.get("v")));
  } else {
    target.fail("'" + path + "' is a value, not a table");
  }
}

}  // namespace sphield::core
