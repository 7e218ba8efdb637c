add_executable(sph_cli main.cpp)
set_target_properties(sph_cli PROPERTIES OUTPUT_NAME sph RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(sph_cli PRIVATE sph::sph sph_verification CLI11::CLI11)
