// Dimension names and the SoA particle container's size bookkeeping.
#include "core/particle_set.hpp"

#include <stdexcept>

namespace sphield::core {

std::string to_string(Dimension d) {
  switch (d) {
    case Dimension::planar:
      return "planar";
    case Dimension::axisymmetric:
      return "axisymmetric";
    case Dimension::three_d:
      return "3d";
  }
  throw std::logic_error("to_string: unhandled Dimension");
}

Dimension dimension_from_string(const std::string& s) {
  for (const auto d : {Dimension::planar, Dimension::axisymmetric, Dimension::three_d}) {
    if (s == to_string(d)) return d;
  }
  throw std::invalid_argument("unknown dimension '" + s + "'; use planar, axisymmetric or 3d");
}

int spatial_dimension(Dimension d) { return d == Dimension::three_d ? 3 : 2; }

void ParticleSet::resize(std::size_t n) {
  position.resize(n, Vec3d{0.0, 0.0, 0.0});
  velocity.resize(n, Vec3d{0.0, 0.0, 0.0});
  mass.resize(n, 0.0);
  volume.resize(n, 0.0);
  smoothing_length.resize(n, 0.0);
  density.resize(n, 0.0);
  pressure.resize(n, 0.0);
  material.resize(n, 0);
  body.resize(n, 0);
}

namespace {

void check_length(const std::string& field, std::size_t length, std::size_t expected) {
  if (length != expected) {
    throw std::logic_error("ParticleSet: field '" + field + "' has " + std::to_string(length) +
                           " entries, expected " + std::to_string(expected));
  }
}

}  // namespace

void ParticleSet::check_consistent() const {
  const std::size_t n = size();
  check_length("position", position.size(), n);
  check_length("velocity", velocity.size(), n);
  check_length("volume", volume.size(), n);
  check_length("smoothing_length", smoothing_length.size(), n);
  check_length("density", density.size(), n);
  check_length("pressure", pressure.size(), n);
  check_length("material", material.size(), n);
  check_length("body", body.size(), n);
  for (const auto& [name, values] : scalars) check_length(name, values.size(), n);
  for (const auto& [name, values] : tensors) check_length(name, values.size(), n);
}

}  // namespace sphield::core
