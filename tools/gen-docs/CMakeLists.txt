# sphield-gen-docs: prints the generated pages of the user guide (docs/case-reference.md,
# docs/study-reference.md, docs/material-reference.md). Added from the top level with
# add_subdirectory(tools/gen-docs).
add_executable(sphield-gen-docs main.cpp)
target_link_libraries(sphield-gen-docs PRIVATE sphield::core sphield::studies sphield::solver
                      sphield::warnings)
