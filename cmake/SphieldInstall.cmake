# What `cmake --install` and `cpack -G DEB` put where (docs/install.md):
#
#   bin/sphield-*                          the programs of SPHIELD_PROGRAMS below
#   share/sphield/materials/               the material library (materials/)
#   share/sphield/examples/cases/          the shipped cases (cases/)
#   share/sphield/examples/studies/        the example studies (studies/examples/), their base
#                                          case paths rewritten to ../cases/
#   share/sphield/examples/validation/     sphield-validate's test database (bench/validation/)
#   share/doc/sphield/                     README.md and the user guide (docs/)
#   share/man/man1/sphield-*.1.gz          man pages, made from each program's --help (help2man)
#   share/bash-completion/completions/     bash completion (generated from each --help)
#
# The binaries find share/sphield/materials relative to their own executable
# (core/install_paths.hpp), so an installed tree works at any prefix. A build tree has the
# same shape: <build>/share/sphield/materials is a link to the source tree's materials/, made
# here at configure time, so that no source path is compiled into any binary.
#
# Not installed: the calibration tools (sphield-calibrate-spall, -composite: they refit the
# constants of materials/ from the measurements kept in the source tree), sphield-gen-docs (it
# regenerates docs/ in the source tree) and the benchmark programs (developer measurements).
include(GNUInstallDirs)

# The installed programs, "target|one-line summary" (the man page's NAME line). A target that
# this build tree lacks (SPHIELD_SKIP, a sanitizer build) is left out.
set(SPHIELD_PROGRAMS
  "sphield-layout|particle layout of a debris-shield case (CGAL geometry, HDF5, VTU)"
  "sphield-solve|SPH simulation of a hypervelocity impact on a debris shield"
  "sphield-post|fragments, debris cloud and rear-wall verdict of an sphield run"
  "sphield-study|ballistic limit curves by sweep and bisection over sphield runs"
  "sphield-report|HTML and Markdown report of an sphield study or run"
  "sphield-run|one impact end to end: layout, solve, post and report"
  "sphield-validate|checks of the toolchain against experiments and analytic answers"
)

set(SPHIELD_DATA_DIR ${CMAKE_INSTALL_DATADIR}/sphield)

# Build tree: <build>/share/sphield/materials -> <source>/materials.
set(sphield_build_materials ${PROJECT_BINARY_DIR}/share/sphield/materials)
if(NOT IS_SYMLINK ${sphield_build_materials})
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/sphield)
  if(EXISTS ${sphield_build_materials})
    file(REMOVE_RECURSE ${sphield_build_materials})  # a copy from COPY_ON_ERROR: make it anew
  endif()
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/materials ${sphield_build_materials}
       SYMBOLIC COPY_ON_ERROR RESULT sphield_link_result)
  if(NOT sphield_link_result EQUAL 0)
    message(FATAL_ERROR "cannot link ${sphield_build_materials} to the source materials: ${sphield_link_result}")
  endif()
endif()

# The example studies name their base case as ../../cases/<name>.toml (from studies/examples/);
# installed, the cases sit in ../cases/. Any other case path is an error here, not a broken
# installed example.
set(sphield_installed_studies "")
file(GLOB sphield_example_studies ${PROJECT_SOURCE_DIR}/studies/examples/*.toml)
foreach(study IN LISTS sphield_example_studies)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${study})
  file(READ ${study} text)
  string(REGEX MATCHALL "\ncase = \"[^\"]*\"" case_lines "${text}")
  foreach(line IN LISTS case_lines)
    if(NOT line MATCHES "\ncase = \"\\.\\./\\.\\./cases/[^/\"]+\\.toml\"")
      message(FATAL_ERROR "${study}: ${line}: an installed example study must name its base case "
                          "as ../../cases/NAME.toml (cmake/SphieldInstall.cmake rewrites it)")
    endif()
  endforeach()
  string(REGEX REPLACE "\ncase = \"\\.\\./\\.\\./cases/" "\ncase = \"../cases/" text "${text}")
  get_filename_component(name ${study} NAME)
  set(out ${PROJECT_BINARY_DIR}/install-examples/studies/${name})
  file(WRITE ${out}.new "${text}")
  file(COPY_FILE ${out}.new ${out} ONLY_IF_DIFFERENT)
  file(REMOVE ${out}.new)
  list(APPEND sphield_installed_studies ${out})
endforeach()

# Programs, man pages and bash completion.
# Both run the built programs (--help): not in a sanitizer build (a development build that
# nobody installs, whose programs may report at exit).
find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
set(sphield_man_pages_on OFF)
if(SPHIELD_SANITIZE)
  message(STATUS "sanitizer build: no man pages, no bash completion")
elseif(NOT HELP2MAN_EXECUTABLE OR NOT GZIP_EXECUTABLE)
  message(WARNING "help2man or gzip not found: no man pages (scripts/setup.sh installs help2man)")
else()
  set(sphield_man_pages_on ON)
endif()
set(sphield_installed_names "")
set(sphield_man_pages "")
foreach(entry IN LISTS SPHIELD_PROGRAMS)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 program)
  list(GET parts 1 summary)
  if(NOT TARGET ${program})
    continue()
  endif()
  install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  list(APPEND sphield_installed_names ${program})
  if(sphield_man_pages_on)
    set(page ${PROJECT_BINARY_DIR}/man/${program}.1)
    add_custom_command(OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${HELP2MAN_EXECUTABLE} --no-info --section=1 --name=${summary}
              --include=${PROJECT_SOURCE_DIR}/cmake/sphield-man.h2m --output=${page} $<TARGET_FILE:${program}>
      COMMAND ${GZIP_EXECUTABLE} -9nf ${page}
      DEPENDS ${program} ${PROJECT_SOURCE_DIR}/cmake/sphield-man.h2m
      COMMENT "Man page ${program}.1 (help2man)"
      VERBATIM)
    list(APPEND sphield_man_pages ${page}.gz)
  endif()
endforeach()
if(sphield_man_pages)
  add_custom_target(sphield-man ALL DEPENDS ${sphield_man_pages})
  install(FILES ${sphield_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
if(sphield_installed_names AND NOT SPHIELD_SANITIZE)
  list(JOIN sphield_installed_names " " programs)
  set(completion ${PROJECT_BINARY_DIR}/completion/sphield)
  set(completion_targets "")
  foreach(program IN LISTS sphield_installed_names)
    list(APPEND completion_targets $<TARGET_FILE:${program}>)
  endforeach()
  add_custom_command(OUTPUT ${completion}
    COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/make_completion.sh ${completion} ${completion_targets}
    DEPENDS ${sphield_installed_names} ${PROJECT_SOURCE_DIR}/cmake/make_completion.sh
    COMMENT "Bash completion for ${programs}"
    VERBATIM)
  add_custom_target(sphield-completion ALL DEPENDS ${completion})
  # bash-completion loads completions/<command> on first use: the same script under each name.
  foreach(program IN LISTS sphield_installed_names)
    install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
            RENAME ${program})
  endforeach()
endif()

# Data and documentation.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/materials/ DESTINATION ${SPHIELD_DATA_DIR}/materials
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/cases/README.md ${PROJECT_SOURCE_DIR}/cases/whipple-c93.toml
              ${PROJECT_SOURCE_DIR}/cases/seed-al-cfrp-al.toml
        DESTINATION ${SPHIELD_DATA_DIR}/examples/cases)
install(FILES ${sphield_installed_studies} DESTINATION ${SPHIELD_DATA_DIR}/examples/studies)
# The Whipple-shield test database for sphield-validate, with its licence.
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/validation/whipple_tests_calibration.csv)
  install(FILES ${PROJECT_SOURCE_DIR}/bench/validation/whipple_tests_calibration.csv
                ${PROJECT_SOURCE_DIR}/bench/validation/LICENSE-pyBLOSSUM.md
          DESTINATION ${SPHIELD_DATA_DIR}/examples/validation)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/guide)

# The Debian package: cpack -G DEB in the build tree -> sphield_<version>_<arch>.deb, installing
# to /usr. Its Depends: the shared libraries' packages (dpkg-shlibdeps: libhdf5, libvtk9, CGAL's
# libgmp/libmpfr, OpenMPI, ...) and the programs the toolchain starts.
set(CPACK_PACKAGE_NAME sphield)
set(CPACK_PACKAGE_VENDOR "sphield")
set(CPACK_PACKAGE_CONTACT "sphield maintainers <sphield@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "SPH toolchain for spacecraft debris shields")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "sphield makes the particle layout of a multi-layer debris shield, simulates the\n"
    "hypervelocity impact with Smoothed Particle Hydrodynamics and thermo-damage material\n"
    "models, decides whether the rear wall failed, sweeps projectile size and velocity into a\n"
    "ballistic limit curve, and writes VTK/HDF5 output and an HTML report.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# sphield-report draws with gnuplot and renders under xvfb-run (needs xauth); sphield-study
# spreads cases with mpirun.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox, xvfb, xauth, openmpi-bin")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion, man-db")
include(CPack)
