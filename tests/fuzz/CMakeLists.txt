# libFuzzer targets, built only with G2U_SANITIZE=ON (scripts/fuzz): one executable per parser that
# reads outside bytes, g2u_fuzz_NAME from NAME_fuzz.cpp, and g2u_fuzz_seeds, which writes their
# seed corpus from the project's own encoders and data/ files (never a downloaded corpus).
function(g2u_add_fuzz name)
  add_executable(g2u_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  target_include_directories(g2u_fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(g2u_fuzz_${name} PRIVATE ${ARGN} g2u_warnings)
  target_link_options(g2u_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(g2u_fuzz_${name} PRIVATE G2U_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endfunction()

g2u_add_fuzz(glove_frame g2u_pipeline)
g2u_add_fuzz(glove_auth g2u_app)
g2u_add_fuzz(haptic_command g2u_fw_core g2u_app)
g2u_add_fuzz(mavlink g2u_mavlink)
g2u_add_fuzz(http_routes g2u_app nlohmann_json::nlohmann_json)
g2u_add_fuzz(config g2u_app nlohmann_json::nlohmann_json)
g2u_add_fuzz(scenario g2u_glove)
g2u_add_fuzz(world g2u_uavsim)
g2u_add_fuzz(column_codec g2u_storage)
g2u_add_fuzz(input_codec g2u_storage)

add_executable(g2u_fuzz_seeds ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.cpp)
target_include_directories(g2u_fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(g2u_fuzz_seeds PRIVATE g2u_app g2u_glove g2u_storage g2u_mavlink nlohmann_json::nlohmann_json
                      g2u_warnings)
target_compile_definitions(g2u_fuzz_seeds PRIVATE G2U_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
