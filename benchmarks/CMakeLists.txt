file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(sph_bench ${BENCH_SOURCES})
set_target_properties(sph_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(sph_bench PRIVATE sph::sph benchmark::benchmark benchmark::benchmark_main)
