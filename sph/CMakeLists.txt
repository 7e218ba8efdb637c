add_library(sph
  src/cell_list.cpp
  src/case_file.cpp
)
add_library(sph::sph ALIAS sph)
target_include_directories(sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt sph_warnings
  PRIVATE tomlplusplus::tomlplusplus)
