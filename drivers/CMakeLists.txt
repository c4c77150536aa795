add_executable(jetpick main.cpp Converge.cpp Groove.cpp RunCut.cpp StudyCommon.cpp Sweep.cpp)
add_dependencies(jetpick jetpick_version)
target_include_directories(jetpick PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(jetpick PRIVATE jetpick_core jetpick_io jetpick_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus)
set_target_properties(jetpick PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(jetpick PRIVATE JETPICK_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
