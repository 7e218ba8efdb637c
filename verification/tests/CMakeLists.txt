include(GoogleTest)
add_executable(verification_unit_tests
  test_report.cpp
  test_convergence.cpp
)
target_link_libraries(verification_unit_tests PRIVATE sph_verification GTest::gtest_main)
gtest_discover_tests(verification_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The quick verification tier, one CTest test per case, so `make test` runs it.
foreach(case_name kernel_consistency approximation_convergence)
  add_test(NAME verify_quick_${case_name}
           COMMAND sph_cli verify --tier quick --case ${case_name} --report ${PROJECT_BINARY_DIR}/reports/quick --quiet)
  set_tests_properties(verify_quick_${case_name} PROPERTIES LABELS verify TIMEOUT 900)
endforeach()
