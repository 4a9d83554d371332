#pragma once
// What a run's verdict monitor (sphield-solve, solver/verdict_monitor.hpp) needs to know of one
// snapshot, measured with the post-processor's own per-snapshot analysis (run_analysis.hpp), so
// that the solver stops a run on exactly the verdict sphield-post will find in its snapshots.
//
// Definitions (the rear wall is frame.rear_wall(), its intact part and the debris as in
// layer_integrity.hpp and debris_cloud.hpp; "axial" along the stacking axis, shield_frame.hpp):
//   rear_wall_mode        the rear wall's failure mode in this snapshot (analyse_snapshot).
//   debris_at_rear_wall   debris mass touching the rear wall > 0: at or beyond its original
//                         front face or within its own h short of it (debris_cloud.hpp).
//   rear_wall_dissipation_j   sum of m D (D the specific dissipation, seed eq 8) over the rear
//                         wall's intact part and its loose material behind its rear face (not
//                         intact, not spall, centre past the original rear face): the plastic
//                         work done in what can still tear, break or shed spall.
//   rear_wall_intact_mass_kg  the mass of the rear wall's intact part.
//   loose_speed_m_s       the largest axial velocity (away from the wall: +axial) of that loose
//                         material behind the rear face; 0 when there is none.
//   incoming_momentum_kg_m_s  the axial momentum of the debris still short of the rear wall's
//                         front face that moves towards it fast enough to reach it within
//                         `horizon_s` (distance / axial speed <= horizon): what may still load it.
//   arrived_momentum_kg_m_s   axial momentum of the debris at the rear wall plus that of the rear
//                         wall itself (post.json's peak_momentum_reaching_wall_kg_m_s, this
//                         snapshot's value).
#include <filesystem>
#include <optional>

#include "postproc/post_options.hpp"
#include "postproc/run_analysis.hpp"

namespace sphield::postproc {

struct SettleEvidence {
  double time_s = 0;
  FailureMode rear_wall_mode = FailureMode::none;
  bool debris_at_rear_wall = false;
  double rear_wall_dissipation_j = 0;
  double rear_wall_intact_mass_kg = 0;
  double loose_speed_m_s = 0;
  double incoming_momentum_kg_m_s = 0;
  double arrived_momentum_kg_m_s = 0;
};

/// The evidence of one snapshot. analysis and detail are analyse_snapshot()'s results for
/// particles (detail with its masks filled).
[[nodiscard]] SettleEvidence settle_evidence(const ParticleSet& particles, const ShieldFrame& frame,
                                             const SnapshotAnalysis& analysis,
                                             const SnapshotDetail& detail, double horizon_s);

/// The judge of a run in progress: settle_evidence() of a state of the run in run_dir, analysed
/// as sphield-post analyses a snapshot (analyse_snapshot with options) in the frame sphield-post
/// takes, frame_for_run() of the run's first snapshot on disk (kept once read; before any
/// snapshot is on disk, of the state itself).
class RunJudge {
 public:
  explicit RunJudge(std::filesystem::path run_dir, PostOptions options = {});
  [[nodiscard]] SettleEvidence operator()(const ParticleSet& state, double horizon_s);

 private:
  std::filesystem::path run_dir_;
  PostOptions options_;
  std::optional<ShieldFrame> frame_;
};

}  // namespace sphield::postproc
