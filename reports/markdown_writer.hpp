#pragma once
// report.md: the same document in GitHub-flavoured Markdown; figures reference the PNG files in
// the figures folder by a path relative to the Markdown file.
#include <filesystem>
#include <string>

#include "reports/document.hpp"

namespace sphield::reports {

/// markdown_directory: the folder report.md is written to (figure paths are made relative to it).
[[nodiscard]] std::string to_markdown(const Document& document,
                                      const std::filesystem::path& markdown_directory);

}  // namespace sphield::reports
