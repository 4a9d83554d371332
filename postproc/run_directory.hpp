#pragma once
// The run directory as sphield-post reads and writes it:
//   RUN/snapshots/NNNNNN.h5   input, ParticleSet files (core/particle_file.hpp), in name order
//   RUN/summary.json          input, optional: its "status" is copied into post.json; its run_id
//                             and snapshot count identify the run: every snapshot must carry
//                             that run_id (root attribute) and an index below the count, else
//                             InputError (a stale snapshot of an earlier run). Without
//                             summary.json every snapshot must carry the first one's run_id.
//   POST.json                 output (-o), post_report.hpp
//   <POST.json's folder>/post/fragments.vtu        last snapshot + fragment_id, fragment_mass_kg,
//                                                  broken, debris, rear_wall_intact,
//                                                  rear_wall_spall
//   <POST.json's folder>/post/fragments.csv        fragments of the last snapshot
//   <POST.json's folder>/post/rear_wall_damage.csv damage map of the rear wall, last snapshot
// The shield frame comes from the case text stored in the first snapshot (case_toml, read with
// core::read_case_text); when it is missing or unreadable, from the particles (with a
// warning in post.json).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "postproc/post_options.hpp"
#include "postproc/post_report.hpp"
#include "postproc/run_analysis.hpp"

namespace sphield::postproc {

/// RUN/snapshots/*.h5 sorted by file name. Throws core::InputError when RUN is not a folder
/// or holds no snapshot.
[[nodiscard]] std::vector<std::filesystem::path> list_snapshots(
    const std::filesystem::path& run_dir);

/// The frame for a run from its first snapshot (see above); warnings collects what fell back.
[[nodiscard]] ShieldFrame frame_for_run(const ParticleSet& first,
                                        const std::filesystem::path& source,
                                        std::vector<std::string>& warnings);

struct RunAnalysis {
  ShieldFrame frame;
  std::vector<SnapshotAnalysis> snapshots;  // time order
  RunVerdict verdict;
  ParticleSet last;  // the last snapshot, for the VTU and the maps
  SnapshotDetail last_detail;
  RunInfo info;
};

/// Reads and analyses every snapshot of RUN in turn (one in memory at a time); progress(k, n,
/// analysis) is called after each. Throws core::InputError for unreadable input, non-finite
/// or out-of-range state (the particle file reader's checks) and snapshots of another run.
[[nodiscard]] RunAnalysis analyse_run(
    const std::filesystem::path& run_dir, const PostOptions& options,
    const std::function<void(std::size_t, std::size_t, const SnapshotAnalysis&)>& progress = {});

/// Writes post.json at json_file and the post/ folder beside it. Returns the files written.
std::vector<std::filesystem::path> write_post_outputs(const RunAnalysis& run,
                                                      const PostOptions& options,
                                                      const std::filesystem::path& json_file);

/// Writes text atomically (core/atomic_file.hpp). Throws core::IoError on failure.
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace sphield::postproc
