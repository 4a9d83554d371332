#pragma once
// The case-file reference of the user guide (docs/case-reference.md), generated from the key
// declarations of case_keys(): the reader and the guide share one list, so they cannot disagree.
// Printed by sphield-gen-docs (tools/gen-docs); tests/docs checks the committed file against it.
#include <string>

namespace sphield::core {

/// docs/case-reference.md as Markdown: one table per section (key, type, unit, default, range,
/// description), then the unit spellings accepted for each quantity kind the keys use.
[[nodiscard]] std::string case_reference_markdown();

}  // namespace sphield::core
