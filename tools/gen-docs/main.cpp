// sphield-gen-docs case-reference > docs/case-reference.md
// Prints the generated parts of the user guide (docs/) on stdout. The test sphield-tests-docs
// compares the committed files with this output.
#include <cstring>
#include <iostream>

#include "core/case_reference.hpp"

int main(int argc, char** argv) {
  constexpr const char* usage =
      "usage: sphield-gen-docs case-reference > docs/case-reference.md\n"
      "Prints the case-file reference of the user guide, generated from the case reader's key "
      "declarations.\n";
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::cout << usage;
    return 0;
  }
  if (argc != 2 || std::strcmp(argv[1], "case-reference") != 0) {
    std::cerr << "error: expected one argument, case-reference (see --help)\n";
    return 2;
  }
  std::cout << sphield::core::case_reference_markdown();
  return std::cout ? 0 : 1;
}
