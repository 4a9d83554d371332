// "Shield and materials": the layers, the projectile, the case settings, and every material with
// the sources of its constants.
#include <fmt/format.h>

#include <map>

#include "reports/material_records.hpp"
#include "reports/report_sections.hpp"
#include "reports/text_format.hpp"

namespace sphield::reports::detail {

namespace fs = std::filesystem;

void shield_tables(Context& ctx, const core::Case& c, const fs::path& materials_dir, bool study) {
  Table layers;
  layers.caption =
      "Shield (front to back; positions along the impact axis from the bumper's front face)";
  layers.header = {"layer",           "material",   "thickness (mm)",   "gap (mm)",
                   "front face (mm)", "width (mm)", "layup angle (deg)"};
  layers.numeric = {false, false, true, true, true, true, true};
  for (const auto& l : c.layers) {
    layers.rows.push_back({l.name, l.material, format_number(l.thickness_m, 1e3, 4),
                           format_number(l.gap_m, 1e3, 4), format_number(l.front_m, 1e3, 5),
                           format_number(l.width_m, 1e3, 4),
                           format_number(l.layup_angle_rad, rad_to_deg, 3)});
  }
  ctx.doc.table(layers);
  const auto& p = c.projectile;
  Table threat;
  threat.caption = study
                       ? "Projectile of the base case (the study varies its diameter and velocity)"
                       : "Projectile";
  threat.header = {"material",        "shape",       "diameter (mm)",
                   "velocity (km/s)", "angle (deg)", "standoff (mm)"};
  threat.numeric = {false, false, true, true, true, true};
  threat.rows.push_back({p.material, core::to_string(p.shape), format_number(p.diameter_m, 1e3, 5),
                         format_number(p.velocity_m_s, 1e-3, 4),
                         format_number(p.angle_rad, rad_to_deg, 3),
                         format_number(p.standoff_m, 1e3, 4)});
  ctx.doc.table(threat);
  Table settings;
  settings.caption = "Case settings";
  settings.header = {"setting", "value"};
  settings.rows = {
      {"case", c.name + " (" + c.source.string() + ")"},
      {"dimension", core::to_string(c.dimension)},
      {"particle spacing", mm(c.spacing_m)},
      {"end time", fmt::format("{:.4g} µs", c.end_time_s * 1e6)},
      {"kernel", core::to_string(c.solver.kernel)},
      {"artificial stress", c.solver.artificial_stress
                                ? fmt::format("on (ε = {:g})", c.solver.artificial_stress_epsilon)
                                : "off"},
      {"artificial viscosity",
       fmt::format("α = {:g}, β = {:g}", c.solver.artificial_viscosity_alpha,
                   c.solver.artificial_viscosity_beta)},
      {"material models", c.solver.material_model},
      {"materials folder", materials_dir.string()}};
  ctx.doc.table(settings);

  // Materials with their sources.
  std::map<std::string, std::vector<std::string>> used_by;
  used_by[p.material].push_back("projectile");
  for (const auto& l : c.layers) used_by[l.material].push_back(l.name);
  Table materials;
  materials.caption = "Materials and the sources of their constants (materials/<name>.toml)";
  materials.header = {"material", "used by", "model", "density", "section", "source", "notes"};
  for (const auto& [name, users] : used_by) {
    std::string who;
    for (std::size_t i = 0; i < users.size(); ++i) who += (i ? ", " : "") + users[i];
    const auto record = read_material_record(materials_dir, name);
    if (!record.error.empty()) {
      materials.rows.push_back({name, who, "-", "-", "-", "-", record.error});
      ctx.notices.push_back("material " + name + ": " + record.error);
      ctx.input_problems.push_back(ctx.notices.back());
      continue;
    }
    bool first = true;
    for (const auto& s : record.sections) {
      materials.rows.push_back({first ? name : "", first ? who : "", first ? record.model : "",
                                first ? record.density : "", s.section,
                                s.source.empty() ? "(no source given)" : s.source, s.notes});
      first = false;
    }
  }
  ctx.doc.table(materials);
}

}  // namespace sphield::reports::detail
