# sphield::geometry — the CGAL shapes and the layout generator, and the VTU writer (VTK).
add_library(sphield_geometry
  vtu_writer.cpp
  shapes.cpp
  layout.cpp
)
add_library(sphield::geometry ALIAS sphield_geometry)
target_link_libraries(sphield_geometry
  PUBLIC sphield::core
  PRIVATE sphield::warnings CGAL::CGAL ${VTK_LIBRARIES})

add_executable(sphield-layout sphield_layout_main.cpp)
target_link_libraries(sphield-layout PRIVATE sphield::geometry sphield::warnings CLI11::CLI11 spdlog::spdlog)
