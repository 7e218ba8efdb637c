include(GoogleTest)
file(GLOB VERIFY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(verification_unit_tests ${VERIFY_TEST_SOURCES})
if(SPH_GCC12_AVX512_WORKAROUND)  # see the top-level CMakeLists.txt (GCC bug 105593)
  set_source_files_properties(test_net_strain.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(verification_unit_tests PRIVATE sph_verification GTest::gtest_main GTest::gmock)
gtest_discover_tests(verification_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The quick verification tier, one CTest test per case, so `make test` runs every case end to end: a test
# fails when its case cannot be set up or run (bad case file, NaN, particle lost, exception). Whether the
# checks pass is the job of `make verify` / `make verify-quick`, whose exit status says so. Keep this list equal to
# the registry (verification/src/registry.cpp); a test in verification_unit_tests checks that it is.
# One thread each: CTest runs two of them at once on a 2-core machine.
set(SPH_QUICK_CASES kernel_consistency approximation_convergence hydrostatic_column dam_break channel_flow simple_shear geostatic_column column_collapse bearing_capacity_clay bearing_capacity_sand falling_head consolidation sheet_pile_seepage)
# The longest cases' seconds on one thread (CI, 2026-12-20) as CTest's COST, so that `ctest -j` starts them first
# and the short ones fill in beside them; a fresh build directory has no timing history of its own.
set(SPH_QUICK_COST_bearing_capacity_sand 400)
set(SPH_QUICK_COST_falling_head 270)
set(SPH_QUICK_COST_bearing_capacity_clay 165)
set(SPH_QUICK_COST_sheet_pile_seepage 160)
set(SPH_QUICK_COST_column_collapse 110)
set(SPH_QUICK_COST_consolidation 100)
set(SPH_QUICK_COST_simple_shear 85)
set(SPH_QUICK_COST_channel_flow 75)
foreach(case_name ${SPH_QUICK_CASES})
  add_test(NAME verify_quick_${case_name}
           COMMAND sph_cli verify --tier quick --case ${case_name} --threads 1 --runs-only
                   --report ${PROJECT_BINARY_DIR}/reports/quick/${case_name} --quiet)
  set_tests_properties(verify_quick_${case_name} PROPERTIES LABELS verify TIMEOUT 900)
  if(DEFINED SPH_QUICK_COST_${case_name})
    set_tests_properties(verify_quick_${case_name} PROPERTIES COST ${SPH_QUICK_COST_${case_name}})
  endif()
endforeach()

# Every case file in both tiers sets up (every key read and checked) without running: a full-tier case file that
# no CI run executes still gets its bad key or value caught here, in seconds.
foreach(tier quick full)
  add_test(NAME verify_setup_${tier}
           COMMAND sph_cli verify --tier ${tier} --setup-only --no-figures --quiet
                   --report ${PROJECT_BINARY_DIR}/reports/setup_${tier})
  set_tests_properties(verify_setup_${tier} PROPERTIES LABELS verify TIMEOUT 300)
endforeach()
