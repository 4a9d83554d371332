#pragma once
// The particle fields of a Simulation, declared once. Each entry of ParticleFields::all names
// one per-particle array of Simulation (one std::vector per component, SoA) with its unit, its
// role, when a run has it, what ghosts do with it, and which dataset it is in checkpoints,
// layouts and snapshots. Sizing, re-sorting (permute), ghosts, snapshots and checkpoints iterate
// this list (solver/particle_fields.cpp); none of them lists the fields again. The arrays stay
// members of Simulation (x_, v_, rho_, ...), which the step and the pair passes read directly.
//
// Adding a field: a member array in simulation.hpp, one entry here, and the code that computes
// it (docs/architecture.md, "How to add a particle field"). The dataset names are a file-format
// contract (docs/outputs.md): extend, never rename. Computed snapshot datasets (the material
// state's damage variables, the volume, ...) are declared in ParticleFields::snapshot_outputs.
//
// Units are those of a 3-D run: a planar run's masses and volumes are per metre of depth, an
// axisymmetric run's masses are its rings' and its volumes V = m / (2 pi r rho).
//
// Not particle fields: the step's work arrays (x_build_, a_old_), the neighbour list and the
// pair passes' per-pair and per-pass arrays (pair_*, records, sums).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "core/case.hpp"
#include "core/particle_set.hpp"
#include "solver/detail/checkpoint_io.hpp"
#include "solver/simulation.hpp"

namespace sphield::solver {

/// Whether a field travels with its particle.
enum class FieldRole : std::uint8_t {
  /// The particle's state: carried through every re-sort. Checkpointed where the entry names a
  /// checkpoint dataset; otherwise recomputed at a restart from the checkpointed fields.
  state,
  /// Recomputed by every step before it is read: not re-sorted, never checkpointed.
  per_step,
};

/// Which runs have the field; in the others its array is empty and every operation skips it.
enum class FieldPresence : std::uint8_t {
  always,            ///< every run
  hourglass,         ///< solver.hourglass_stiffness > 0 (the reference configuration)
  force_correction,  ///< solver.force_correction (which needs solver.gradient_correction)
  clamp,             ///< after Simulation::fix_particles() (clamped plates of the tests)
};

/// When the ghosts (solver/ghosts.hpp: indices size() and up) take their sources' values. A
/// ghosted field's arrays hold the real particles and the ghosts, the others real ones only.
enum class GhostCopy : std::uint8_t {
  none,                   ///< real particles only
  at_build,               ///< when the ghosts are made (constant between neighbour rebuilds)
  kinematics,             ///< before each gradient pass (positions, velocities, h, density)
  stress,                 ///< after each material update (stress terms, sound speed)
  kinematics_and_stress,  ///< both (the failed flag: the material update changes it)
};

/// How a mirror image transforms a ghosted value (a periodic image shifts positions only).
enum class GhostTransform : std::uint8_t {
  scalar,            ///< copied unchanged
  position,          ///< mirrored coordinates negated, x shifted by a periodic image's period
  vector,            ///< mirrored components negated (velocities)
  symmetric_tensor,  ///< 6 components xx yy zz xy xz yz: xy, xz, yz by the mirror signs' product
  matrix,            ///< Mat3 C -> S C S with S = diag(sign_x, sign_y, 1)
};

/// One field's declaration (everything but the member it points to).
struct FieldInfo {
  std::string_view name;  ///< short name, as in the equations (x, rho, P, ...)
  std::string_view unit;  ///< SI unit of a stored value ("1": dimensionless)
  FieldRole role = FieldRole::state;
  FieldPresence presence = FieldPresence::always;
  GhostCopy ghost = GhostCopy::none;
  GhostTransform transform = GhostTransform::scalar;
  /// Key in the checkpoint (detail::CheckpointData; HDF5 dataset /checkpoint/d_KEY for doubles,
  /// i_KEY for integers); a field of several components appends the component index (p_x ->
  /// p_x0, p_x1, p_x2). Empty: not checkpointed.
  std::string_view checkpoint = {};
  /// For checkpoints written before the field existed: the key whose values stand in. Empty: such
  /// a checkpoint is refused.
  std::string_view checkpoint_fallback = {};
  /// For checkpoints written before the field existed, with no fallback key: zeros (a rate that
  /// older runs did not keep, whose absence costs one step's part of a small term).
  bool checkpoint_zero_if_absent = false;
  /// Initial value from this dataset of the layout (/particles/NAME); empty: none. A layout
  /// without an optional dataset (a further scalar) leaves the field at zero.
  std::string_view layout = {};
  /// Written to snapshots as this dataset (/particles/NAME); empty: not written.
  std::string_view snapshot = {};
};

/// A declared field: its description and the Simulation member holding its array(s), either
/// `std::vector<T> Simulation::*` or, for several components, `std::vector<T> (Simulation::*)[C]`.
template <class Member>
struct Field {
  FieldInfo info;
  Member member;
};

template <class Member>
constexpr Field<Member> field(Member member, FieldInfo info) {
  return {info, member};
}

namespace detail {
template <class Member>
struct member_of;
template <class Class, class Value>
struct member_of<Value Class::*> {
  using type = Value;
};
/// The member's type: std::vector<T> or std::vector<T>[C].
template <class Member>
using member_t = typename member_of<Member>::type;
}  // namespace detail

/// A snapshot dataset computed from the fields (not a copy of one): its name, unit, whether
/// only 3-D runs write it, and its value at particle i (current, sorted order).
struct SnapshotOutput {
  std::string_view name;
  std::string_view unit;
  bool three_d_only;
  double (*value)(const Simulation&, std::size_t i);
};

/// A symmetric-tensor snapshot dataset (xx yy zz xy xz yz) computed from the fields.
struct SnapshotTensor {
  std::string_view name;
  std::string_view unit;
  std::array<double, 6> (*value)(const Simulation&, std::size_t i);
};

/// The declaration and the operations that iterate it (Simulation's and its tests').
struct ParticleFields {
  static constexpr auto all = std::tuple{
      // The particle's state, checkpointed.
      field(&Simulation::x_, {.name = "x",
                              .unit = "m",
                              .ghost = GhostCopy::kinematics,
                              .transform = GhostTransform::position,
                              .checkpoint = "p_x",
                              .layout = "position",
                              .snapshot = "position"}),
      field(&Simulation::v_, {.name = "v",
                              .unit = "m/s",
                              .ghost = GhostCopy::kinematics,
                              .transform = GhostTransform::vector,
                              .checkpoint = "p_v",
                              .layout = "velocity",
                              .snapshot = "velocity"}),
      field(&Simulation::a_, {.name = "a", .unit = "m/s^2", .checkpoint = "p_a"}),
      field(&Simulation::m_, {.name = "m",
                              .unit = "kg",
                              .ghost = GhostCopy::at_build,
                              .checkpoint = "p_m",
                              .layout = "mass",
                              .snapshot = "mass"}),
      field(&Simulation::h_, {.name = "h",
                              .unit = "m",
                              .ghost = GhostCopy::kinematics,
                              .checkpoint = "p_h",
                              .layout = "smoothing_length",
                              .snapshot = "smoothing_length"}),
      // Ghosted for the ring radius max(r, h0 / 4) of a ghost partner (axisymmetric contact).
      field(&Simulation::h0_, {.name = "h0",
                               .unit = "m",
                               .ghost = GhostCopy::at_build,
                               .checkpoint = "p_h0",
                               .layout = "smoothing_length"}),
      field(&Simulation::rho_, {.name = "rho",
                                .unit = "kg/m^3",
                                .ghost = GhostCopy::kinematics,
                                .checkpoint = "p_rho",
                                .layout = "density",
                                .snapshot = "density"}),
      field(&Simulation::rho_init_, {.name = "rho_init",
                                     .unit = "kg/m^3",
                                     .checkpoint = "p_rho_init",
                                     .checkpoint_fallback = "p_rho",
                                     .layout = "density"}),
      field(&Simulation::e_, {.name = "e",
                              .unit = "J/kg",
                              .checkpoint = "p_e",
                              .layout = "specific_internal_energy",
                              .snapshot = "specific_internal_energy"}),
      field(&Simulation::de_, {.name = "de", .unit = "W/kg", .checkpoint = "p_de"}),
      // The artificial viscosity's part of de (its heating, which the material's temperature
      // takes as shock heating), from the same force pass as de.
      field(&Simulation::visc_heat_, {.name = "de_visc",
                                      .unit = "W/kg",
                                      .checkpoint = "p_de_visc",
                                      .checkpoint_zero_if_absent = true}),
      field(&Simulation::body_, {.name = "body",
                                 .unit = "1",
                                 .ghost = GhostCopy::at_build,
                                 .checkpoint = "body",
                                 .layout = "body",
                                 .snapshot = "body"}),
      field(&Simulation::material_, {.name = "material",
                                     .unit = "1",
                                     .checkpoint = "material",
                                     .layout = "material",
                                     .snapshot = "material"}),
      field(&Simulation::id_, {.name = "id", .unit = "1", .checkpoint = "id"}),
      field(&Simulation::state_,
            {.name = "material state", .unit = "SI", .checkpoint = "material_state"}),
      field(&Simulation::X0_, {.name = "X0",
                               .unit = "m",
                               .presence = FieldPresence::hourglass,
                               .checkpoint = "p_X0_",
                               .layout = "position"}),
      field(&Simulation::F_, {.name = "F",
                              .unit = "1",
                              .presence = FieldPresence::hourglass,
                              .checkpoint = "deformation_gradient"}),
      // The particle's state, recomputed at a restart (from the case and the material state).
      field(&Simulation::kappa_, {.name = "kappa", .unit = "W/m/K", .ghost = GhostCopy::at_build}),
      field(&Simulation::vol_, {.name = "V", .unit = "m^3", .ghost = GhostCopy::kinematics}),
      field(&Simulation::temp_, {.name = "T", .unit = "K", .ghost = GhostCopy::kinematics}),
      field(&Simulation::failed_,
            {.name = "failed", .unit = "1", .ghost = GhostCopy::kinematics_and_stress}),
      field(&Simulation::fixed_, {.name = "fixed", .unit = "1", .presence = FieldPresence::clamp}),
      // Recomputed by every step.
      field(&Simulation::cs_, {.name = "c",
                               .unit = "m/s",
                               .role = FieldRole::per_step,
                               .ghost = GhostCopy::stress,
                               .snapshot = "sound_speed"}),
      field(&Simulation::p_,
            {.name = "p", .unit = "Pa", .role = FieldRole::per_step, .ghost = GhostCopy::stress}),
      field(&Simulation::P_, {.name = "P",
                              .unit = "Pa m^6/kg^2",
                              .role = FieldRole::per_step,
                              .ghost = GhostCopy::stress,
                              .transform = GhostTransform::symmetric_tensor}),
      field(&Simulation::R_, {.name = "R",
                              .unit = "Pa m^6/kg^2",
                              .role = FieldRole::per_step,
                              .ghost = GhostCopy::stress,
                              .transform = GhostTransform::symmetric_tensor}),
      field(&Simulation::corr_, {.name = "C",
                                 .unit = "1",
                                 .role = FieldRole::per_step,
                                 .presence = FieldPresence::force_correction,
                                 .ghost = GhostCopy::stress,
                                 .transform = GhostTransform::matrix}),
      field(&Simulation::L_, {.name = "L", .unit = "1/s", .role = FieldRole::per_step}),
      field(&Simulation::cond_,
            {.name = "conduction", .unit = "W/kg", .role = FieldRole::per_step}),
      field(&Simulation::grad_t2_,
            {.name = "|grad T|^2", .unit = "K^2/m^2", .role = FieldRole::per_step}),
      field(&Simulation::vsig_, {.name = "v_sig", .unit = "m/s", .role = FieldRole::per_step}),
  };

  static constexpr std::array snapshot_outputs = {
      SnapshotOutput{"volume", "m^3", false,
                     [](const Simulation& s, std::size_t i) { return s.m_[i] / s.rho_[i]; }},
      SnapshotOutput{"pressure", "Pa", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].pressure; }},
      SnapshotOutput{"temperature", "K", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].temperature; }},
      SnapshotOutput{"volume_damage", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].volume_damage; }},
      SnapshotOutput{"shear_damage", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].shear_damage; }},
      SnapshotOutput{
          "specific_dissipation", "J/kg", false,
          [](const Simulation& s, std::size_t i) { return s.state_[i].specific_dissipation; }},
      SnapshotOutput{
          "failed", "1", false,
          [](const Simulation& s, std::size_t i) { return s.state_[i].failed ? 1.0 : 0.0; }},
      SnapshotOutput{"plastic_strain", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].plastic_strain; }},
      SnapshotOutput{"damage_x", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_x; }},
      SnapshotOutput{"damage_y", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_y; }},
      SnapshotOutput{"damage_xy", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_xy; }},
      // 2-D: the hoop (axisymmetric) or out-of-plane (planar) component.
      SnapshotOutput{"damage_z", "1", false,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_z; }},
      SnapshotOutput{"damage_xz", "1", true,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_xz; }},
      SnapshotOutput{"damage_yz", "1", true,
                     [](const Simulation& s, std::size_t i) { return s.state_[i].damage_yz; }},
  };

  static constexpr std::array snapshot_tensors = {
      SnapshotTensor{"deviatoric_stress", "Pa",
                     [](const Simulation& s, std::size_t i) {
                       const Mat3& S = s.state_[i].deviatoric_stress;
                       return std::array<double, 6>{S(0, 0), S(1, 1), S(2, 2),
                                                    S(0, 1), S(0, 2), S(1, 2)};
                     }},
  };

  /// Calls f(field) for each declared field, in declaration order.
  template <class F>
  static void for_each(F&& f) {
    std::apply([&](const auto&... each) { (f(each), ...); }, all);
  }

  /// Components of a field's member: 1 for std::vector<T>, C for std::vector<T>[C].
  template <class Member>
  static constexpr std::size_t components =
      std::is_array_v<detail::member_t<Member>> ? std::extent_v<detail::member_t<Member>> : 1;

  /// Component k's array of a field in s.
  template <class S, class Member>
  static auto& array(S& s, Member member, std::size_t k) {
    if constexpr (std::is_array_v<detail::member_t<Member>>) {
      return (s.*member)[k];
    } else {
      (void)k;
      return s.*member;
    }
  }

  /// Whether runs of case c have fields of this presence (clamp: decided by fix_particles()).
  static bool present_in(FieldPresence presence, const core::Case& c);

  // ---- The operations (solver/particle_fields.cpp) ----

  /// Sizes every field the case has to s.n_ real particles (zero) and fills those with a layout
  /// dataset from the layout.
  static void load_layout(Simulation& s, const core::ParticleSet& layout);
  /// Sets every field without a checkpoint dataset that the case has to s.n_ zeros (the state
  /// recomputed at a restart, and the per-step fields).
  static void reset_derived(Simulation& s);
  /// Re-sorts every state field: new index k takes old index order[k] (real particles).
  static void permute(Simulation& s, const std::vector<std::uint32_t>& order);
  /// After s.ghosts_.make(): sizes every ghosted field to real particles + ghosts and copies the
  /// GhostCopy::at_build fields to the ghosts.
  static void make_ghost_arrays(Simulation& s);
  /// Copies the fields copied at `when` (kinematics or stress) to the ghosts, transformed.
  static void copy_to_ghosts(Simulation& s, GhostCopy when);
  /// The snapshot: every field with a snapshot dataset and every snapshot output, in the
  /// layout's order (particle ids).
  static core::ParticleSet snapshot(const Simulation& s);
  /// Every checkpointed field of s into cp (first s.n_ entries, current order).
  static void save(const Simulation& s, detail::CheckpointData& cp);
  /// Every checkpointed field the case c has from cp into s (InputError naming file and the
  /// dataset when one is missing or has the wrong length).
  static void restore(Simulation& s, const detail::CheckpointData& cp, const core::Case& c,
                      const std::filesystem::path& file);
};

}  // namespace sphield::solver
