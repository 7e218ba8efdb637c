cmake_minimum_required(VERSION 3.25)
project(sph_geo VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPH_NATIVE "Compile for the host CPU (-march=native)" ON)
option(SPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPH_BUILD_TESTS "Build the unit tests" ON)
option(SPH_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)

add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE -Wall -Wextra -Wpedantic)
# No errno from the math library: std::sqrt becomes the bare instruction (IEEE-exact either way, so results are
# unchanged) and the pair loops lose a branch per pair. Nothing reads errno after a math call.
target_compile_options(sph_warnings INTERFACE -fno-math-errno)
# Also for the sanitizer build, so that it checks the code the release build runs (the AVX-512 neighbour scan).
if(SPH_NATIVE)
  target_compile_options(sph_warnings INTERFACE -march=native)
endif()
# GCC 12's avx512fintrin.h self-initialises a dummy vector (`__m256d __Y = __Y;` in _mm512_extractf64x4_pd), which
# -Wmaybe-uninitialized reports wherever Eigen's AVX-512 reductions are inlined (GCC bug 105593; Debian 12's GCC
# 12.2 has it, later releases do not: the test below keeps the workaround for every GCC 12, which costs nothing).
# The sources where that happens silence that one warning (verification/CMakeLists.txt, verification/tests/).
set(SPH_GCC12_AVX512_WORKAROUND OFF)
if(SPH_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(SPH_GCC12_AVX512_WORKAROUND ON)
endif()
if(SPH_SANITIZE)
  target_compile_options(sph_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sph_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(sph)
add_subdirectory(verification)
add_subdirectory(sph/app)

if(SPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(sph/tests)
  add_subdirectory(verification/tests)
endif()
if(SPH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
