// The verdict monitor's evidence of one snapshot (settle_evidence.hpp).
#include "postproc/settle_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/input_error.hpp"
#include "core/particle_file.hpp"
#include "postproc/run_directory.hpp"

namespace sphield::postproc {

SettleEvidence settle_evidence(const ParticleSet& ps, const ShieldFrame& frame,
                               const SnapshotAnalysis& analysis, const SnapshotDetail& detail,
                               double horizon_s) {
  const std::size_t n = ps.size();
  if (detail.rear_wall_intact.size() != n || detail.rear_wall_spall.size() != n ||
      detail.debris.size() != n) {
    throw std::invalid_argument("settle_evidence: the detail's masks differ from the particles");
  }
  SettleEvidence e;
  e.time_s = analysis.time_s;
  e.rear_wall_mode = analysis.rear_wall().mode;
  e.debris_at_rear_wall = analysis.debris.touching_rear_wall_mass_kg > 0;
  e.arrived_momentum_kg_m_s = analysis.debris.at_rear_wall.axial_momentum_kg_m_s +
                              analysis.debris.rear_wall_axial_momentum_kg_m_s;

  const Dimension dim = ps.dimension;
  const auto ax = static_cast<std::size_t>(axial_axis(dim));
  const LayerFrame& wall = frame.rear_wall();

  const auto dissipation = ps.scalars.find("specific_dissipation");
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.body[i] != wall.body) continue;
    const bool intact = detail.rear_wall_intact[i] != 0;
    const bool loose_behind =
        !intact && !detail.rear_wall_spall[i] && ps.position[i][ax] > wall.rear_m;
    if (!intact && !loose_behind) continue;
    if (intact) e.rear_wall_intact_mass_kg += ps.mass[i];
    if (loose_behind) e.loose_speed_m_s = std::max(e.loose_speed_m_s, ps.velocity[i][ax]);
    if (dissipation != ps.scalars.end()) {
      e.rear_wall_dissipation_j += ps.mass[i] * dissipation->second[i];
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (!detail.debris[i]) continue;
    const double gap = wall.front_m - ps.position[i][ax];
    const double v = ps.velocity[i][ax];
    if (gap > 0 && v > 0 && gap <= v * horizon_s) e.incoming_momentum_kg_m_s += ps.mass[i] * v;
  }
  return e;
}

RunJudge::RunJudge(std::filesystem::path run_dir, PostOptions options)
    : run_dir_(std::move(run_dir)), options_(options) {
  check_options(options_);
}

SettleEvidence RunJudge::operator()(const ParticleSet& state, double horizon_s) {
  std::vector<std::string> warnings;
  if (!frame_) {
    std::vector<std::filesystem::path> files;
    try {
      files = list_snapshots(run_dir_);
    } catch (const core::InputError&) {
      // no snapshot on disk yet (a restart into an empty folder): this state's frame for now
    }
    if (!files.empty()) {
      frame_ = frame_for_run(core::read_particle_file(files.front()), files.front(), warnings);
    }
  }
  const ShieldFrame frame = frame_ ? *frame_ : frame_for_run(state, "state", warnings);
  SnapshotDetail detail;
  const SnapshotAnalysis analysis = analyse_snapshot(state, frame, options_, &detail);
  return settle_evidence(state, frame, analysis, detail, horizon_s);
}

}  // namespace sphield::postproc
