#pragma once
// VTK XML unstructured grid (.vtu) of particles (vertex cells) with every field as a point array,
// and the .pvd collection that makes a time series open in ParaView with one click.
// Both are written atomically (core/atomic_file.hpp): IoError on failure, earlier file kept.
#include <filesystem>
#include <utility>
#include <vector>

#include "core/particle_set.hpp"

namespace sphield::geometry {

using core::ParticleSet;

/// Every base field, scalar and tensor of the set becomes a point array (binary, compressed).
void write_vtu(const std::filesystem::path& file, const ParticleSet& particles);

/// (time_s, file relative to the pvd's folder) pairs -> a ParaView .pvd collection.
void write_pvd(const std::filesystem::path& file,
               const std::vector<std::pair<double, std::filesystem::path>>& entries);

}  // namespace sphield::geometry
