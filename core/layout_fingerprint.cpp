// The layout fingerprint: canonical "key = value" lines of the case keys the layout depends on,
// hashed with FNV-1a 64.
#include "core/layout_fingerprint.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>

#include "core/input_error.hpp"
#include "core/material_density.hpp"

namespace sphield::core {

namespace {

std::string si(double value, const char* unit) {
  return fmt::format("{}{}{}", value, *unit != '\0' ? " " : "", unit);
}

std::string file_hash(const std::filesystem::path& file, const std::string& key,
                      const std::filesystem::path& source) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) {
    throw InputError(input_error_text(source.string(), 0, key, file.string(),
                                      "cannot read the file (needed for the layout fingerprint)"));
  }
  return "fnv1a64:" + fnv1a64_hex(bytes.str());
}

}  // namespace

std::string fnv1a64_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char b : bytes) {
    h ^= b;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string LayoutFingerprint::text() const {
  std::string out;
  for (const auto& [key, value] : keys) out += key + " = " + value + "\n";
  return out;
}

LayoutFingerprint LayoutFingerprint::from_text(const std::string& text) {
  LayoutFingerprint f;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    f.keys.emplace_back(line.substr(0, eq), line.substr(eq + 3));
  }
  f.hash = "fnv1a64:" + fnv1a64_hex(f.text());
  return f;
}

LayoutFingerprint layout_fingerprint(const Case& c) {
  LayoutFingerprint f;
  auto add = [&](const std::string& key, const std::string& value) {
    f.keys.emplace_back(key, value);
  };
  std::map<std::string, double> densities;
  auto density = [&](const std::string& material) {
    auto it = densities.find(material);
    if (it == densities.end()) {
      it = densities.emplace(material, material_density(c.materials_dir, material)).first;
    }
    return si(it->second, "kg/m^3");
  };
  add("case.dimension", to_string(c.dimension));
  add("case.spacing", si(c.spacing_m, "m"));
  add("case.lattice", to_string(c.lattice));
  add("case.smoothing_length_factor", si(c.smoothing_length_factor, ""));
  add("case.symmetry", to_string(c.symmetry));
  const Projectile& p = c.projectile;
  add("projectile.material", p.material);
  add("projectile.density", density(p.material));
  add("projectile.shape", to_string(p.shape));
  if (p.shape != ProjectileShape::mesh) add("projectile.diameter", si(p.diameter_m, "m"));
  if (p.shape == ProjectileShape::cylinder) add("projectile.length", si(p.length_m, "m"));
  if (p.shape == ProjectileShape::mesh) {
    add("projectile.file", file_hash(p.mesh_file, "projectile.file", c.source));
    add("projectile.scale", si(p.mesh_scale, "m"));
  }
  add("projectile.velocity", si(p.velocity_m_s, "m/s"));
  add("projectile.angle", si(p.angle_rad, "rad"));
  add("projectile.standoff", si(p.standoff_m, "m"));
  add("layers", std::to_string(c.layers.size()));
  for (std::size_t k = 0; k < c.layers.size(); ++k) {
    const Layer& l = c.layers[k];
    const std::string prefix = fmt::format("layer[{}].", k + 1);
    add(prefix + "name", l.name);
    add(prefix + "material", l.material);
    add(prefix + "density", density(l.material));
    add(prefix + "thickness", si(l.thickness_m, "m"));
    add(prefix + "gap", si(l.gap_m, "m"));
    add(prefix + "width", si(l.width_m, "m"));
  }
  f.hash = "fnv1a64:" + fnv1a64_hex(f.text());
  return f;
}

std::vector<std::string> fingerprint_differences(const LayoutFingerprint& ours,
                                                 const LayoutFingerprint& theirs,
                                                 const std::string& theirs_name) {
  std::map<std::string, std::string> other(theirs.keys.begin(), theirs.keys.end());
  std::vector<std::string> out;
  for (const auto& [key, value] : ours.keys) {
    const auto it = other.find(key);
    const std::string there = it == other.end() ? "absent" : it->second;
    if (there != value)
      out.push_back(fmt::format("{} = {} ({}: {})", key, value, theirs_name, there));
    if (it != other.end()) other.erase(it);
  }
  for (const auto& [key, value] : theirs.keys) {
    if (other.contains(key))
      out.push_back(fmt::format("{} = absent ({}: {})", key, theirs_name, value));
  }
  return out;
}

}  // namespace sphield::core
