#pragma once
// The keys of a study file, declared once (core/parameters.hpp): read_study() takes their kinds,
// defaults and ranges from study_keys(), and docs/study-reference.md is generated from it
// (study_reference_markdown(), printed by sphield-gen-docs study-reference).
#include <string>

#include "core/parameters.hpp"

namespace sphield::studies {

/// Every key of a study file, its sections included ("study", "study.bisection", ...).
[[nodiscard]] const core::KeyTable& study_keys();

/// docs/study-reference.md as Markdown.
[[nodiscard]] std::string study_reference_markdown();

}  // namespace sphield::studies
