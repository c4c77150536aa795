include(Catch)
add_executable(jetpick_tests
  main.cpp
  test_band.cpp
  test_converge.cpp
  test_coupling.cpp
  test_cut.cpp
  test_groove.cpp
  test_groove_cli.cpp
  test_hex.cpp
  test_layout.cpp
  test_io.cpp
  test_material.cpp
  test_pick.cpp
  test_scene.cpp
  test_solver.cpp
  test_spectrum.cpp
  test_sph.cpp
  test_summary.cpp
  test_sweep.cpp
  test_verify.cpp
)
target_link_libraries(jetpick_tests PRIVATE jetpick_drivers jetpick_warnings Catch2::Catch2)
target_compile_definitions(jetpick_tests PRIVATE JETPICK_BINARY="$<TARGET_FILE:jetpick>"
                                                 JETPICK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 JETPICK_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
add_dependencies(jetpick_tests jetpick)
# [slow] cases stay out of the default run: `ctest -L slow` or `jetpick_tests [slow]` runs them.
catch_discover_tests(jetpick_tests TEST_SPEC "~[slow]")

# Formatting is part of the test run: the committed .clang-format is the style.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE _sources CONFIGURE_DEPENDS
       ${CMAKE_SOURCE_DIR}/core/*.h ${CMAKE_SOURCE_DIR}/core/*.cpp
       ${CMAKE_SOURCE_DIR}/io/*.h ${CMAKE_SOURCE_DIR}/io/*.cpp
       ${CMAKE_SOURCE_DIR}/drivers/*.cpp ${CMAKE_SOURCE_DIR}/drivers/*.h ${CMAKE_SOURCE_DIR}/tests/*.cpp ${CMAKE_SOURCE_DIR}/tests/*.h)
  add_test(NAME clang-format COMMAND ${CLANG_FORMAT} --dry-run --Werror ${_sources})
endif()

# validation/: the report's logic on made-up runs whose marks are known, and the CI smoke run of
# one validation case through validation/run.sh, its report checked against the run's own files.
add_test(NAME validation-report
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/check_validation_report.py ${CMAKE_SOURCE_DIR}/tools
                 ${CMAKE_SOURCE_DIR}/validation/reference.json)
add_test(NAME validation-set
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/check_validation_set.py ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:jetpick> ${CMAKE_CURRENT_BINARY_DIR}/validation_set)
add_test(NAME validation-smoke
         COMMAND bash -c "bash '${CMAKE_SOURCE_DIR}/validation/run.sh' --smoke --threads 2 --binary '$<TARGET_FILE:jetpick>' --out '${CMAKE_CURRENT_BINARY_DIR}/validation_smoke' && /usr/bin/python3 '${CMAKE_SOURCE_DIR}/tests/check_validation_smoke.py' '${CMAKE_CURRENT_BINARY_DIR}/validation_smoke'")

# The layers of core/: no include from a lower layer into a higher one, no two objects of the core
# library calling each other (tests/check_layers.py).
add_test(NAME layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/check_layers.py ${CMAKE_SOURCE_DIR}
                             ${CMAKE_BINARY_DIR}/core/CMakeFiles/jetpick_core.dir)
