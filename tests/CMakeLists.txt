include(Catch)
add_executable(jetpick_tests
  main.cpp
)
target_link_libraries(jetpick_tests PRIVATE jetpick_core jetpick_io jetpick_warnings Catch2::Catch2)
catch_discover_tests(jetpick_tests TEST_SPEC "~[slow]")
