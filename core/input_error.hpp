#pragma once
// User-input errors: one line naming the file, the key (with its line) and the value.
// Thrown by every reader of user files (case, study, material, layout); the binaries catch it,
// print "error: <what()>" on stderr and exit with status 2.
#include <stdexcept>
#include <string>

namespace sphield::core {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The text with its control characters escaped (newline as \n, tab as \t, others as \xNN), so
/// that a message quoting a user's value (a TOML multi-line string, a file name) stays one line.
[[nodiscard]] std::string one_line(const std::string& text);

/// "FILE:LINE: key 'KEY' = VALUE: REASON" (LINE omitted when 0, VALUE omitted when empty); every
/// part passed through one_line().
/// VALUE is quoted here ('-1 mm'); an empty FILE drops "FILE:LINE: ", an empty KEY "key 'KEY'".
[[nodiscard]] std::string input_error_text(const std::string& file, int line,
                                           const std::string& key, const std::string& value,
                                           const std::string& reason);

}  // namespace sphield::core
