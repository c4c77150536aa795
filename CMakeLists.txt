cmake_minimum_required(VERSION 3.22)
project(jetpick VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings are errors whenever the CI variable is set (CI runs `bash .ci/run` with CI=true).
if(DEFINED ENV{CI})
  set(_werror_default ON)
else()
  set(_werror_default OFF)
endif()
option(JETPICK_WERROR "Treat compiler warnings as errors" ${_werror_default})
option(JETPICK_NATIVE "Tune for the build machine (-march=native)" ON)

list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS iostreams)
find_package(OpenVDB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_library(jetpick_warnings INTERFACE)
target_compile_options(jetpick_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                  -Wno-sign-conversion
                                                  # GCC 12 false positives inside Eigen's AVX-512 paths
                                                  -Wno-maybe-uninitialized)
if(JETPICK_WERROR)
  target_compile_options(jetpick_warnings INTERFACE -Werror)
endif()
if(JETPICK_NATIVE)
  target_compile_options(jetpick_warnings INTERFACE -march=native)
endif()
# sqrt without the errno branch, so that the element loops vectorise (nothing reads errno).
target_compile_options(jetpick_warnings INTERFACE -fno-math-errno)

# Build provenance: regenerated at every build so the git hash and dirty flag are never stale.
add_custom_target(
  jetpick_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/jetpick_version.h
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX_ID=${CMAKE_CXX_COMPILER_ID}
          -DCXX_VERSION=${CMAKE_CXX_COMPILER_VERSION} -P ${CMAKE_SOURCE_DIR}/tools/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/jetpick_version.h
  COMMENT "Recording git version")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(drivers)

enable_testing()
add_subdirectory(tests)
