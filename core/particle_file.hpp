#pragma once
// HDF5 particle files (layouts, snapshots, checkpoints). Schema (version particle_schema_version):
//   /particles/<field>        one dataset per field, named in full: position, velocity (N x 3),
//                             mass, volume, smoothing_length, density, pressure (N), material,
//                             body (N, int32), every ParticleSet::scalars entry (N), every
//                             ParticleSet::tensors entry (N x 6)
//   root attributes           schema_version (int), time_s (double), dimension (string),
//                             spacing_m (double), case_toml (string),
//                             body_names, material_names (string arrays, by id),
//                             particle_count (uint64)
//   optional root attributes  one string each, absent in older files (ParticleFileOptions::
//                             root_text): run_id (snapshots: the run that wrote them, as in
//                             summary.json), layout_fingerprint and layout_keys (layouts:
//                             core/layout_fingerprint.hpp)
// Writing is atomic and disk-full safe (core/atomic_file.hpp): FILE.tmp, fsync, rename; on
// failure the previous FILE is kept and IoError is thrown.
// Reading validates what it takes and throws InputError naming the file, the dataset and the
// first bad index: attribute types, dataset presence, type class and shape ([N], [N x 3],
// [N x 6]), finite values everywhere, mass, volume, smoothing_length and density > 0, material
// and body ids within their name lists, particle_count equal to N.
// Extra groups (e.g. /solver for checkpoint state) may be added by writers; readers ignore them.
#include <filesystem>
#include <map>
#include <string>

#include "core/particle_set.hpp"

namespace sphield::core {

/// Writes atomically (to FILE.tmp, fsync, rename). Throws IoError (a std::runtime_error) on I/O
/// failure, leaving any earlier FILE intact.
void write_particle_file(const std::filesystem::path& file, const ParticleSet& particles);

/// Writer settings beyond the defaults.
struct ParticleFileOptions {
  /// gzip level 0-9 of the datasets (chunked, with the shuffle filter) from 1024 particles up;
  /// 0 stores them uncompressed (faster checkpoints). Lossless either way.
  int deflate_level = 1;
  /// The schema_version attribute written; anything but particle_schema_version is for testing
  /// readers' version checks.
  int schema_version = particle_schema_version;
  /// Optional root string attributes (name -> text), e.g. run_id; not the schema's names.
  std::map<std::string, std::string> root_text;
};
void write_particle_file(const std::filesystem::path& file, const ParticleSet& particles,
                         const ParticleFileOptions& options);
/// Reads every dataset under /particles/. Throws InputError naming the file and what is wrong
/// (missing file, not HDF5, missing dataset, wrong schema version, a value out of range).
[[nodiscard]] ParticleSet read_particle_file(const std::filesystem::path& file);
/// The same; root_text (if not null) receives every optional root string attribute present.
[[nodiscard]] ParticleSet read_particle_file(const std::filesystem::path& file,
                                             std::map<std::string, std::string>* root_text);

}  // namespace sphield::core
