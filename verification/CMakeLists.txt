# The verification harness and its cases (library sph_verification, used by the `sph` program and tests).
file(GLOB VERIFY_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analytic/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cases/*/*.cpp)
add_library(sph_verification ${VERIFY_SOURCES})
target_include_directories(sph_verification PUBLIC harness cases analytic)
target_link_libraries(sph_verification PUBLIC sph::sph GSL::gsl nlohmann_json::nlohmann_json)
target_compile_definitions(sph_verification PUBLIC SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SPH_GCC12_AVX512_WORKAROUND)  # see the top-level CMakeLists.txt (GCC bug 105593)
  set_source_files_properties(cases/sheet_pile_seepage/sheet_pile_seepage.cpp PROPERTIES COMPILE_OPTIONS
                              -Wno-maybe-uninitialized)
endif()
