# Scene files, overrides and writers. The only library that touches files.
add_library(jetpick_io
  GrooveMesh.cpp
  Output.cpp
  Progress.cpp
  SceneFile.cpp
  SummaryFile.cpp
  SweepFile.cpp
  VdbFile.cpp
)
target_include_directories(jetpick_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jetpick_io PUBLIC jetpick_core PRIVATE jetpick_warnings tomlplusplus::tomlplusplus
                      OpenVDB::openvdb)
target_link_libraries(jetpick_io PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
