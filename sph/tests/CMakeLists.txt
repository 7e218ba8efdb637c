include(GoogleTest)
add_executable(sph_unit_tests
  test_kernels.cpp
  test_neighbors.cpp
  test_case_file.cpp
)
target_link_libraries(sph_unit_tests PRIVATE sph::sph GTest::gtest_main)
gtest_discover_tests(sph_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
