// The one-line text of user-input errors: "FILE:LINE: key 'KEY' = 'VALUE': REASON".
#include "core/input_error.hpp"

#include <fmt/format.h>

namespace sphield::core {

std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out.append("\\n");
    } else if (c == '\r') {
      out.append("\\r");
    } else if (c == '\t') {
      out.append("\\t");
    } else if (u < 0x20 || u == 0x7f) {
      out.append(fmt::format("\\x{:02x}", u));
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string input_error_text(const std::string& file, int line, const std::string& key,
                             const std::string& value, const std::string& reason) {
  // Appended piece by piece (GCC 12 warns spuriously on "x" + std::string temporaries).
  std::string text;
  if (!file.empty()) {
    text.append(one_line(file));
    if (line > 0) text.append(":").append(std::to_string(line));
    text.append(": ");
  }
  if (!key.empty()) {
    text.append("key '").append(one_line(key)).append("'");
    if (!value.empty()) text.append(" = '").append(one_line(value)).append("'");
    text.append(": ");
  } else if (!value.empty()) {
    text.append("value '").append(one_line(value)).append("': ");
  }
  text.append(one_line(reason));
  return text;
}

}  // namespace sphield::core
