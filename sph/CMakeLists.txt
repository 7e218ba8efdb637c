# The solver library. Sources are globbed so that a new file in src/ needs no edit here.
file(GLOB SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph ${SPH_SOURCES})
add_library(sph::sph ALIAS sph)
target_include_directories(sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt sph_warnings
  PRIVATE tomlplusplus::tomlplusplus HDF5::HDF5)
