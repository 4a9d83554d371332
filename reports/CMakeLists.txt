# sphield::reports — the design-review report of a study or a single run: data
# gathering from the toolchain's files (run_inputs, study_inputs, material_records, ble_curve),
# plots with gnuplot (plots), particle renders with VTK off-screen (particle_scene for the data,
# particle_render for the drawing), the document model with its HTML and Markdown writers, and
# the sphield-report binary.
add_library(sphield_reports
  text_format.cpp
  png_info.cpp
  document.cpp
  html_writer.cpp
  markdown_writer.cpp
  material_records.cpp
  run_inputs.cpp
  study_inputs.cpp
  ble_curve.cpp
  gnuplot.cpp
  plots.cpp
  particle_scene.cpp
  particle_render.cpp
  display.cpp
  report_context.cpp
  report_run_tables.cpp
  report_shield.cpp
  report_run_figures.cpp
  report_particle_figures.cpp
  report_provenance.cpp
  report_single_run.cpp
  report_study.cpp
  report_builder.cpp
  validation_report.cpp
)
add_library(sphield::reports ALIAS sphield_reports)
target_link_libraries(sphield_reports
  PUBLIC sphield::postproc sphield::studies sphield::core nlohmann_json::nlohmann_json
  PRIVATE sphield::warnings fmt::fmt tomlplusplus::tomlplusplus
          VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
          VTK::RenderingFreeType VTK::RenderingAnnotation VTK::InteractionStyle VTK::IOImage)
# VTK's object factories (the OpenGL2 render window, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS sphield_reports
  MODULES VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType
          VTK::RenderingAnnotation VTK::InteractionStyle VTK::IOImage)

add_executable(sphield-report sphield_report_main.cpp)
target_link_libraries(sphield-report PRIVATE sphield::reports sphield::warnings CLI11::CLI11 fmt::fmt)
