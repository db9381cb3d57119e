cmake_minimum_required(VERSION 3.25)
project(faceover VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Markerless face-over avatar plugin for virtual studios (Prometheus, Thorne & Chatting)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FACEOVER_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(FACEOVER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACEOVER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FACEOVER_BUILD_BENCH "Build the Google Benchmark programs" ON)

include(GNUInstallDirs)  # install layout (cmake/install.cmake), used by vshost too

# Everything the project builds lands in one place so tests and scripts find binaries.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# ---------------------------------------------------------------------------
# Dependencies: Debian 12 packages only (scripts/setup installs them; reasons in
# docs/dependencies.md).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect calib3d)
find_package(OpenEXR 3.1 REQUIRED CONFIG)
find_package(Imath 3.1 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(glm REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
# Debian installs OpenColorIOConfig.cmake straight into /usr/share/cmake, where
# find_package does not look; pkg-config finds it reliably.
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO>=2.1)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)
find_package(assimp REQUIRED CONFIG)
find_package(meshoptimizer 0.18 REQUIRED CONFIG)  # the avatar's lighter live mesh (render/simplify.h)

# ---------------------------------------------------------------------------
# Project-wide compile settings, applied per target so imported targets stay clean.
add_library(faceover_build_flags INTERFACE)
target_compile_options(faceover_build_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX,C>:-Wall -Wextra -Wpedantic>
  $<$<BOOL:${FACEOVER_WERROR}>:-Werror>)
if(FACEOVER_SANITIZE)
  target_compile_options(faceover_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(faceover_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# faceover_library(<target> ALIAS <ns::name> SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A module library: a static library with its public headers under its own include/ and a
# namespaced alias. Symbol visibility is not set here: the libraries are linked statically,
# and the one shared object (plugin/, faceover.so) hides everything but its entry symbol.
function(faceover_library target)
  cmake_parse_arguments(ARG "" "ALIAS" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(${ARG_ALIAS} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE faceover_build_flags ${ARG_PRIVATE_LIBS})
endfunction()

# faceover_executable(<target> SOURCES ... LIBS ...)
function(faceover_executable target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE faceover_build_flags ${ARG_LIBS})
endfunction()

add_subdirectory(host_sdk_stub)
add_subdirectory(tracker)
add_subdirectory(avatar)
add_subdirectory(plugin)
add_subdirectory(ui)

# cmake --install, the SDK's package config and the .deb (docs/install.md).
include(cmake/install.cmake)

if(FACEOVER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # faceover_test(<target> SOURCES ... LIBS ... [PROPERTIES prop value ...]): one gtest
  # binary, one ctest per TEST(); PROPERTIES are set on every discovered test (e.g. a
  # FIXTURES_REQUIRED or RESOURCE_LOCK).
  function(faceover_test target)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
    add_executable(${target} ${ARG_SOURCES})
    target_link_libraries(${target} PRIVATE faceover_build_flags GTest::gtest GTest::gtest_main ${ARG_LIBS})
    target_compile_definitions(${target} PRIVATE
      FACEOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FACEOVER_BINARY_DIR="${PROJECT_BINARY_DIR}"
      FACEOVER_DATA_CACHE="${PROJECT_SOURCE_DIR}/.cache")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ${ARG_PROPERTIES})
  endfunction()
  add_subdirectory(tests)
endif()
if(FACEOVER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
