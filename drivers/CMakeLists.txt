# The commands: one file each, a library that the program and the tests link.
add_library(jetpick_drivers STATIC
  BenchCommand.cpp
  CommandCommon.cpp
  Converge.cpp
  Groove.cpp
  RunCommand.cpp
  RunCut.cpp
  RunKerf.cpp
  RunSpecimen.cpp
  SceneCommand.cpp
  Snapshots.cpp
  SpectrumCommand.cpp
  StudyCommon.cpp
  Sweep.cpp
  VerifyCommand.cpp
)
add_dependencies(jetpick_drivers jetpick_version)
target_include_directories(jetpick_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jetpick_drivers PUBLIC jetpick_core jetpick_io nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE jetpick_warnings CLI11::CLI11 tomlplusplus::tomlplusplus)
target_compile_definitions(jetpick_drivers PRIVATE JETPICK_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")

add_executable(jetpick main.cpp)
add_dependencies(jetpick jetpick_version)
target_include_directories(jetpick PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jetpick PRIVATE jetpick_drivers jetpick_warnings CLI11::CLI11)
set_target_properties(jetpick PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
