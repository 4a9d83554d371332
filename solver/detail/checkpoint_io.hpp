#pragma once
// Checkpoint files: every state variable of a Simulation, doubles stored bit for bit (HDF5,
// native double), so that a restart continues exactly as the uninterrupted run.
//   /checkpoint/<name>   datasets (double or int32)
//   root attributes      schema_version, time_s, step, dt_s, particles, dimension, spacing_m,
//                        case_toml, body_names, material_names (newline-joined)
// Written in memory and replaced atomically (core/atomic_file.hpp: FILE.tmp, fsync, rename),
// so the previous checkpoint stays whole until the new one is on the disk; an I/O failure throws
// core::IoError. Reading validates what from_checkpoint indexes with (lengths, finite values,
// ids in range, particle ids a permutation) and throws InputError naming the dataset and index.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/particle_set.hpp"
#include "solver/materials/material_point.hpp"

namespace sphield::solver::detail {

struct CheckpointData {
  core::ParticleSet meta;  // names, case text, dimension, spacing (no particles)
  double time = 0;
  std::uint64_t step = 0;
  double dt = 0;
  std::size_t n = 0;
  std::map<std::string, std::vector<double>> doubles;
  std::map<std::string, std::vector<std::int32_t>> ints;
};

inline constexpr std::size_t material_point_doubles = 26;
void pack(const MaterialPoint& mp, double* out);
void unpack(const double* in, MaterialPoint& mp);

void write_checkpoint_file(const std::filesystem::path& file, const CheckpointData& data);
[[nodiscard]] CheckpointData read_checkpoint_file(const std::filesystem::path& file);

}  // namespace sphield::solver::detail
