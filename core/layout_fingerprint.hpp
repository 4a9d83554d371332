#pragma once
// What a layout was made from: the case keys generate_layout() (geometry/layout.cpp) depends on,
// resolved to SI, and a hash of them. sphield-layout stores both as root attributes of the
// layout (layout_fingerprint, layout_keys); sphield-solve recomputes them from the case it runs
// (after --set) and refuses a layout, or a checkpoint, made from a different case, naming the
// keys that differ. Keys (values in SI, doubles in shortest round-trip form):
//   case.dimension, case.spacing, case.lattice, case.smoothing_length_factor, case.symmetry,
//   projectile.material, projectile.density (of materials/<material>.toml), projectile.shape,
//   projectile.diameter (sphere, cylinder), projectile.length (cylinder), projectile.file
//   (mesh: FNV-1a 64 of the file's bytes), projectile.scale (mesh), projectile.velocity,
//   projectile.angle, projectile.standoff, layers (count), and for each layer k (1-based)
//   layer[k].name, .material, .density, .thickness, .gap, .width.
// Settings the layout does not read (end_time, solver.*, output.*, layup angles) are left out,
// so a restart may change them.
#include <string>
#include <utility>
#include <vector>

#include "core/case.hpp"

namespace sphield::core {

struct LayoutFingerprint {
  std::vector<std::pair<std::string, std::string>> keys;  // (key, value with unit), in order
  std::string hash;                                       // "fnv1a64:<16 hex digits>" of text()

  /// The keys as text, one "key = value" per line (the layout_keys attribute).
  [[nodiscard]] std::string text() const;
  /// Parses text() back (lines without " = " are skipped); hash is recomputed.
  [[nodiscard]] static LayoutFingerprint from_text(const std::string& text);
};

/// The fingerprint of a case (reads the material densities and a mesh file; throws InputError
/// when they cannot be read).
[[nodiscard]] LayoutFingerprint layout_fingerprint(const Case& c);

/// The keys whose values differ, as "key = A (B)" with A from `ours`, B from `theirs`
/// (a key missing on one side shows "absent").
[[nodiscard]] std::vector<std::string> fingerprint_differences(const LayoutFingerprint& ours,
                                                               const LayoutFingerprint& theirs,
                                                               const std::string& theirs_name);

/// FNV-1a 64-bit of bytes, 16 lowercase hex digits.
[[nodiscard]] std::string fnv1a64_hex(const std::string& bytes);

}  // namespace sphield::core
