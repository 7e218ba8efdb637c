# The verification harness and its cases (library sph_verification, used by the `sph` program and tests).
add_library(sph_verification
  src/check.cpp
  src/convergence.cpp
  src/report.cpp
  src/runner.cpp
  src/registry.cpp
  cases/kernel_consistency/kernel_consistency.cpp
  cases/approximation_convergence/approximation_convergence.cpp
)
target_include_directories(sph_verification PUBLIC harness cases analytic)
target_link_libraries(sph_verification PUBLIC sph::sph GSL::gsl nlohmann_json::nlohmann_json)
target_compile_definitions(sph_verification PUBLIC SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
