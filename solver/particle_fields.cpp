// The operations on Simulation's particle fields, each iterating the declaration in
// solver/particle_fields.hpp: sizing, layout input, re-sorting, ghosts, snapshots, checkpoints.
#include "solver/particle_fields.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "core/input_error.hpp"

namespace sphield::solver {
namespace {

using PF = ParticleFields;

template <class Member>
using element_t = typename std::remove_extent_t<detail::member_t<Member>>::value_type;

/// A new entry of a field's array: zero (a matrix: the zero matrix).
template <class T>
T zero() {
  if constexpr (std::is_same_v<T, Mat3>) {
    return Mat3::Zero();
  } else {
    return T{};
  }
}

/// Doubles stored per particle in a checkpoint for an element of type T.
template <class T>
constexpr std::size_t checkpoint_width() {
  if constexpr (std::is_same_v<T, MaterialPoint>) return detail::material_point_doubles;
  if constexpr (std::is_same_v<T, Mat3>) return 9;
  return 1;
}

// What each declaration may say, checked when this file compiles: a ghost transform that fits
// the member's type and components, checkpoints only of types the file stores, nothing of a
// per-step field kept in checkpoints or read from layouts.
template <class Member>
constexpr bool declaration_fits(const Field<Member>& f) {
  using T = element_t<Member>;
  constexpr std::size_t c = PF::components<Member>;
  const bool numeric = std::is_same_v<T, double>;
  bool ok = true;
  switch (f.info.transform) {
    case GhostTransform::scalar:
      break;
    case GhostTransform::position:
    case GhostTransform::vector:
      ok = numeric && c == 3;
      break;
    case GhostTransform::symmetric_tensor:
      ok = numeric && c == 6;
      break;
    case GhostTransform::matrix:
      ok = std::is_same_v<T, Mat3> && c == 1;
      break;
  }
  if (!f.info.checkpoint.empty()) {
    ok = ok && f.info.role == FieldRole::state &&
         (numeric || std::is_same_v<T, std::int32_t> || std::is_same_v<T, MaterialPoint> ||
          std::is_same_v<T, Mat3>);
  }
  if (!f.info.layout.empty() || !f.info.snapshot.empty()) {
    ok = ok && f.info.presence != FieldPresence::clamp &&
         ((numeric && (c == 1 || c == 3)) || (std::is_same_v<T, std::int32_t> && c == 1));
  }
  if (!f.info.layout.empty()) ok = ok && f.info.role == FieldRole::state;
  return ok && !f.info.name.empty() && !f.info.unit.empty();
}
static_assert(
    std::apply([](const auto&... f) { return (declaration_fits(f) && ...); }, PF::all),
    "a particle field's declaration does not fit its member (solver/particle_fields.hpp)");

/// Whether a field's array is in use in this run (always-present fields are, the others once
/// their feature allocated them).
template <class Member>
bool in_use(const Simulation& s, const Field<Member>& f) {
  return f.info.presence == FieldPresence::always || !PF::array(s, f.member, 0).empty();
}

std::string checkpoint_key(std::string_view key, std::size_t components, std::size_t k) {
  return components > 1 ? fmt::format("{}{}", key, k) : std::string(key);
}

// ---- Layout and snapshot datasets by name ---------------------------------------------------

/// The particle set's own double datasets by name (mass, volume, ...), or nullptr.
template <class Set>
auto base_doubles(Set& p, std::string_view name) -> decltype(&p.mass) {
  if (name == "mass") return &p.mass;
  if (name == "volume") return &p.volume;
  if (name == "smoothing_length") return &p.smoothing_length;
  if (name == "density") return &p.density;
  if (name == "pressure") return &p.pressure;
  return nullptr;
}

/// A layout's double dataset, or nullptr where an optional further scalar is absent.
const std::vector<double>* layout_doubles(const core::ParticleSet& p, std::string_view name) {
  if (const auto* base = base_doubles(p, name)) return base;
  const auto it = p.scalars.find(std::string(name));
  return it == p.scalars.end() ? nullptr : &it->second;
}

/// A snapshot's double dataset (a further scalar is added).
std::vector<double>& snapshot_doubles(core::ParticleSet& p, std::string_view name) {
  if (auto* base = base_doubles(p, name)) return *base;
  return p.scalars[std::string(name)];
}

template <class Set>
auto& particle_vectors(Set& p, std::string_view name) {
  if (name == "position") return p.position;
  if (name != "velocity") {
    throw std::logic_error(fmt::format("particle fields: no vector dataset '{}'", name));
  }
  return p.velocity;
}

template <class Set>
auto& particle_ints(Set& p, std::string_view name) {
  if (name == "body") return p.body;
  if (name != "material") {
    throw std::logic_error(fmt::format("particle fields: no integer dataset '{}'", name));
  }
  return p.material;
}

// ---- Ghosts ---------------------------------------------------------------------------------

/// Field f's value(s) at ghost g from its source src, transformed by the ghost's map.
template <class Member>
void copy_to_ghost(Simulation& s, const Field<Member>& f, std::size_t g, std::size_t src,
                   const GhostMap& map) {
  using T = element_t<Member>;
  constexpr std::size_t c = PF::components<Member>;
  auto at = [&](std::size_t k) -> std::vector<T>& { return PF::array(s, f.member, k); };
  if constexpr (std::is_same_v<T, double> && c == 3) {
    if (f.info.transform == GhostTransform::position) {
      at(0)[g] = map.sign_x * at(0)[src] + map.shift_x;
      at(1)[g] = map.sign_y * at(1)[src];
      at(2)[g] = at(2)[src];
      return;
    }
    if (f.info.transform == GhostTransform::vector) {
      at(0)[g] = map.sign_x * at(0)[src];
      at(1)[g] = map.sign_y * at(1)[src];
      at(2)[g] = at(2)[src];
      return;
    }
  }
  if constexpr (std::is_same_v<T, double> && c == 6) {
    if (f.info.transform == GhostTransform::symmetric_tensor) {
      // xx yy zz xy xz yz: a shear component changes sign with each mirrored index.
      const double sign[6] = {1, 1, 1, map.sign_x * map.sign_y, map.sign_x, map.sign_y};
      for (std::size_t k = 0; k < 6; ++k) at(k)[g] = sign[k] * at(k)[src];
      return;
    }
  }
  if constexpr (std::is_same_v<T, Mat3>) {
    if (f.info.transform == GhostTransform::matrix) {
      // Mirror S = diag(sx, sy, 1): C_ghost = S C S (a periodic shift leaves C unchanged).
      const double sg[3] = {map.sign_x, map.sign_y, 1.0};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) at(0)[g](a, b) = sg[a] * sg[b] * at(0)[src](a, b);
      return;
    }
  }
  for (std::size_t k = 0; k < c; ++k) at(k)[g] = at(k)[src];  // GhostTransform::scalar
}

constexpr bool copied_at(GhostCopy field, GhostCopy when) {
  if (field == GhostCopy::kinematics_and_stress) {
    return when == GhostCopy::kinematics || when == GhostCopy::stress;
  }
  return field == when && when != GhostCopy::none;
}

/// Calls f(I) with std::integral_constant I for each declared field's index, so that the
/// declaration std::get<I>(all) is a constant expression in f (the ghost loops' field choices
/// are then made at compile time).
template <class F>
void for_each_index(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::integral_constant<std::size_t, I>{}), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<decltype(PF::all)>>{});
}

}  // namespace

bool ParticleFields::present_in(FieldPresence presence, const core::Case& c) {
  switch (presence) {
    case FieldPresence::always:
      return true;
    case FieldPresence::hourglass:
      return c.solver.hourglass_stiffness > 0;
    case FieldPresence::force_correction:
      return c.solver.force_correction && c.solver.gradient_correction;
    case FieldPresence::clamp:
      return false;
  }
  return false;
}

void ParticleFields::load_layout(Simulation& s, const core::ParticleSet& layout) {
  const std::size_t n = s.n_;
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    constexpr std::size_t c = components<decltype(f.member)>;
    if (!present_in(f.info.presence, s.case_)) return;
    for (std::size_t k = 0; k < c; ++k) array(s, f.member, k).assign(n, zero<T>());
    if (f.info.layout.empty()) return;
    if constexpr (std::is_same_v<T, double> && c == 3) {
      const auto& vectors = particle_vectors(layout, f.info.layout);
      for (std::size_t k = 0; k < 3; ++k) {
        auto& out = array(s, f.member, k);
        for (std::size_t i = 0; i < n; ++i) out[i] = vectors[i][k];
      }
    } else if constexpr (std::is_same_v<T, double> && c == 1) {
      if (const auto* values = layout_doubles(layout, f.info.layout)) s.*f.member = *values;
    } else if constexpr (std::is_same_v<T, std::int32_t> && c == 1) {
      s.*f.member = particle_ints(layout, f.info.layout);
    }
  });
}

void ParticleFields::reset_derived(Simulation& s) {
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    if (!f.info.checkpoint.empty() || !present_in(f.info.presence, s.case_)) return;
    for (std::size_t k = 0; k < components<decltype(f.member)>; ++k) {
      array(s, f.member, k).assign(s.n_, zero<T>());
    }
  });
}

void ParticleFields::permute(Simulation& s, const std::vector<std::uint32_t>& order) {
  // Gathers into a scratch array of the same type and swaps, so the old storage becomes the
  // next scratch: no allocation (and no page faults) once every array has been permuted once.
  const auto n = static_cast<std::int64_t>(s.n_);
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    if (f.info.role != FieldRole::state || !in_use(s, f)) return;
    auto& scratch = std::get<std::vector<T>>(s.permute_scratch_);
    for (std::size_t k = 0; k < components<decltype(f.member)>; ++k) {
      auto& values = array(s, f.member, k);
      scratch.resize(s.n_);
#pragma omp parallel for schedule(static)
      for (std::int64_t i = 0; i < n; ++i) {
        scratch[static_cast<std::size_t>(i)] = values[order[static_cast<std::size_t>(i)]];
      }
      values.swap(scratch);
    }
  });
}

void ParticleFields::make_ghost_arrays(Simulation& s) {
  const std::size_t n = s.n_, total = s.n_total_;
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    if (f.info.ghost == GhostCopy::none || !in_use(s, f)) return;
    for (std::size_t k = 0; k < components<decltype(f.member)>; ++k) {
      array(s, f.member, k).resize(total, zero<T>());
    }
    if (f.info.ghost != GhostCopy::at_build) return;
    for (std::size_t g = n; g < total; ++g) {
      copy_to_ghost(s, f, g, s.ghosts_.source(g - n), s.ghosts_.map(g - n));
    }
  });
}

void ParticleFields::copy_to_ghosts(Simulation& s, GhostCopy when) {
  const std::size_t n = s.n_;
  const auto ghosts = static_cast<std::int64_t>(s.ghosts_.size());
  if (ghosts == 0) return;
  auto copy = [&s, n, ghosts](auto when_c) {
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < ghosts; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::size_t src = s.ghosts_.source(kk);
      const GhostMap map = s.ghosts_.map(kk);
      for_each_index([&](auto index) {
        constexpr const auto& f = std::get<decltype(index)::value>(all);
        if constexpr (copied_at(f.info.ghost, decltype(when_c)::value)) {
          if (in_use(s, f)) copy_to_ghost(s, f, n + kk, src, map);
        }
      });
    }
  };
  if (when == GhostCopy::kinematics) {
    copy(std::integral_constant<GhostCopy, GhostCopy::kinematics>{});
  } else if (when == GhostCopy::stress) {
    copy(std::integral_constant<GhostCopy, GhostCopy::stress>{});
  } else {
    throw std::logic_error("copy_to_ghosts: kinematics or stress");
  }
}

core::ParticleSet ParticleFields::snapshot(const Simulation& s) {
  const std::size_t n = s.n_;
  core::ParticleSet out = s.layout_meta_;
  out.time_s = s.time_;
  out.resize(n);
  std::vector<std::size_t> where(n);  // sorted index of layout particle k
  for (std::size_t i = 0; i < n; ++i) where[static_cast<std::size_t>(s.id_[i])] = i;
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    constexpr std::size_t c = components<decltype(f.member)>;
    if (f.info.snapshot.empty()) return;
    if constexpr (std::is_same_v<T, double> && c == 3) {
      auto& dst = particle_vectors(out, f.info.snapshot);
      for (std::size_t d = 0; d < 3; ++d) {
        const auto& values = array(s, f.member, d);
        const bool used = static_cast<int>(d) < s.dim_;  // 2-D: the third component is 0
        for (std::size_t k = 0; k < n; ++k) dst[k][d] = used ? values[where[k]] : 0.0;
      }
    } else if constexpr (std::is_same_v<T, double> && c == 1) {
      auto& dst = snapshot_doubles(out, f.info.snapshot);
      dst.resize(n);
      for (std::size_t k = 0; k < n; ++k) dst[k] = (s.*f.member)[where[k]];
    } else if constexpr (std::is_same_v<T, std::int32_t> && c == 1) {
      auto& dst = particle_ints(out, f.info.snapshot);
      for (std::size_t k = 0; k < n; ++k) dst[k] = (s.*f.member)[where[k]];
    }
  });
  for (const auto& output : snapshot_outputs) {
    if (output.three_d_only && s.dim_ != 3) continue;
    auto& dst = snapshot_doubles(out, output.name);
    dst.resize(n);
    for (std::size_t k = 0; k < n; ++k) dst[k] = output.value(s, where[k]);
  }
  for (const auto& output : snapshot_tensors) {
    auto& dst = out.tensors[std::string(output.name)];
    dst.resize(n);
    for (std::size_t k = 0; k < n; ++k) dst[k] = output.value(s, where[k]);
  }
  return out;
}

void ParticleFields::save(const Simulation& s, detail::CheckpointData& cp) {
  const std::size_t n = s.n_;
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    constexpr std::size_t c = components<decltype(f.member)>;
    if (f.info.checkpoint.empty() || !in_use(s, f)) return;
    for (std::size_t k = 0; k < c; ++k) {
      const auto& values = array(s, f.member, k);
      const std::string key = checkpoint_key(f.info.checkpoint, c, k);
      if constexpr (std::is_same_v<T, std::int32_t>) {
        cp.ints[key].assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
      } else if constexpr (std::is_same_v<T, double>) {
        cp.doubles[key].assign(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
      } else {
        constexpr std::size_t w = checkpoint_width<T>();
        std::vector<double> packed(n * w);
        for (std::size_t i = 0; i < n; ++i) {
          if constexpr (std::is_same_v<T, MaterialPoint>) {
            detail::pack(values[i], &packed[i * w]);
          } else if constexpr (std::is_same_v<T, Mat3>) {
            for (std::size_t e = 0; e < 9; ++e) packed[i * w + e] = values[i](e / 3, e % 3);
          }
        }
        cp.doubles[key] = std::move(packed);
      }
    }
  });
}

void ParticleFields::restore(Simulation& s, const detail::CheckpointData& cp, const core::Case& c,
                             const std::filesystem::path& file) {
  const std::size_t n = s.n_;
  for_each([&](const auto& f) {
    using T = element_t<decltype(f.member)>;
    constexpr std::size_t comps = components<decltype(f.member)>;
    if (f.info.checkpoint.empty() || !present_in(f.info.presence, c)) return;
    for (std::size_t k = 0; k < comps; ++k) {
      auto& values = array(s, f.member, k);
      std::string key = checkpoint_key(f.info.checkpoint, comps, k);
      const auto& stored = [&]() -> const auto& {
        if constexpr (std::is_same_v<T, std::int32_t>)
          return cp.ints;
        else
          return cp.doubles;
      }
      ();
      auto it = stored.find(key);
      if (it == stored.end() && !f.info.checkpoint_fallback.empty()) {
        it = stored.find(std::string(f.info.checkpoint_fallback));  // an older checkpoint
      }
      if constexpr (std::is_same_v<T, double>) {
        if (it == stored.end() && f.info.checkpoint_zero_if_absent) {
          values.assign(n, 0.0);  // a checkpoint written before the field existed
          continue;
        }
      }
      const char* prefix = std::is_same_v<T, std::int32_t> ? "i_" : "d_";
      if (it == stored.end()) {
        const std::string needed = f.info.presence == FieldPresence::hourglass
                                       ? " (needed by solver.hourglass_stiffness)"
                                   : f.info.presence == FieldPresence::force_correction
                                       ? " (needed by solver.force_correction)"
                                       : "";
        throw core::InputError(
            fmt::format("{}: checkpoint lacks dataset {}{}{}", file.string(), prefix, key, needed));
      }
      constexpr std::size_t w = checkpoint_width<T>();
      if (it->second.size() != n * w) {
        throw core::InputError(
            fmt::format("{}: bad checkpoint: dataset {}{} has {} values, "
                        "expected {}",
                        file.string(), prefix, it->first, it->second.size(), n * w));
      }
      if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int32_t>) {
        values = it->second;
      } else {
        values.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
          if constexpr (std::is_same_v<T, MaterialPoint>) {
            detail::unpack(&it->second[i * w], values[i]);
          } else if constexpr (std::is_same_v<T, Mat3>) {
            for (std::size_t e = 0; e < 9; ++e) values[i](e / 3, e % 3) = it->second[i * w + e];
          }
        }
      }
    }
  });
}

}  // namespace sphield::solver
