#pragma once
// One snapshot's analysis (fragments, every layer's integrity, the debris cloud) and the run's
// verdict over all snapshots.
//
// Verdict over time: failure at any snapshot counts. The rear wall's failure_mode is the most
// severe mode seen (perforation > detached_spall > none); hole_diameter_m, spall_mass_kg,
// max_deflection_m, failed_fraction and material_behind_mass_kg are maxima over the snapshots.
// Cadence: holes, material behind the wall and detached fragments persist once formed, and the
// final snapshot is always analysed, so the failure mode does not depend on the snapshot
// cadence for any failure signature that lasts until the end or for longer than one snapshot
// interval; a transient one shorter than the interval can be missed. The maxima are taken at
// snapshots, so a growing hole is measured to within the growth over the last interval and the
// peak deflection is under-estimated by at most (peak rear-face speed) x (snapshot interval)
// when the wall rebounds between snapshots.
//
// debris_cloud values of the run come from one reference snapshot: the last one in which the
// cloud (with debris present) has not yet reached the rear wall's front face (the free-flight
// cloud a radiograph measures); if it reached it at the first snapshot with debris, that one;
// without debris at any snapshot, the last snapshot.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "postproc/debris_cloud.hpp"
#include "postproc/fragments.hpp"
#include "postproc/layer_integrity.hpp"
#include "postproc/post_options.hpp"
#include "postproc/shield_frame.hpp"

namespace sphield::postproc {

struct SnapshotAnalysis {
  double time_s = 0;
  std::string source;  // where the snapshot came from (file name)
  std::size_t particles = 0;
  std::size_t fragments = 0;           // all fragments of the snapshot (linked across bodies)
  std::vector<LayerIntegrity> layers;  // frame.layers order; per-particle masks emptied
  DebrisCloud debris;
  [[nodiscard]] const LayerIntegrity& rear_wall() const { return layers.back(); }
};

/// Per-particle results of one snapshot, for the fragments VTU/CSV and the damage map.
struct SnapshotDetail {
  std::vector<char> broken;
  Fragmentation fragments;
  std::vector<char> debris;
  std::vector<char> rear_wall_intact;
  std::vector<char> rear_wall_spall;
};

[[nodiscard]] SnapshotAnalysis analyse_snapshot(const ParticleSet& particles,
                                                const ShieldFrame& frame,
                                                const PostOptions& options,
                                                SnapshotDetail* detail = nullptr);

struct LayerVerdict {
  std::string name;
  int body = -1;
  FailureMode mode = FailureMode::none;  // most severe over the snapshots
  bool through_path = false;
  double hole_diameter_m = 0;
  double spall_mass_kg = 0;
  double max_deflection_m = 0;
  double failed_fraction = 0;
  double failed_flag_fraction = 0;
  double damaged_not_failed_fraction = 0;  // at the last snapshot
  double material_behind_mass_kg = 0;
};

struct RunVerdict {
  FailureMode failure_mode = FailureMode::none;
  /// Failure of the rear wall in the sense of the ballistic limit equations: perforation or
  /// detached spall (failure_mode != none).
  bool failed = false;
  std::optional<std::size_t> failure_snapshot;  // first snapshot (time order) showing failure
  LayerVerdict rear_wall;
  std::vector<LayerVerdict> layers;  // every layer, rear wall last
  std::size_t debris_reference = 0;  // index of the reference snapshot
  // Loading of the rear wall, maxima over the snapshots.
  double peak_debris_mass_at_rear_wall_kg = 0;
  double peak_debris_momentum_at_rear_wall_kg_m_s = 0;  // axial
  double peak_debris_energy_at_rear_wall_j = 0;
  double peak_debris_touching_rear_wall_kg = 0;  // DebrisCloud::touching_rear_wall_mass_kg
  /// max over snapshots of (axial momentum of debris at the rear wall + the rear wall's own):
  /// the axial momentum that has reached the rear wall.
  double peak_momentum_reaching_rear_wall_kg_m_s = 0;
  double peak_rear_wall_kinetic_energy_j = 0;
};

/// snapshots in time order (throws std::invalid_argument when empty or out of order).
[[nodiscard]] RunVerdict combine_snapshots(const std::vector<SnapshotAnalysis>& snapshots,
                                           const ShieldFrame& frame);

}  // namespace sphield::postproc
