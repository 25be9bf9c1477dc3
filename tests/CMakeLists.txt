# Tests: one GoogleTest executable per folder (tests mirror the source tree), plus the
# cross-checks against independent implementations (node) and the system tests (real processes).
include(GoogleTest)

# g2u_add_gtest_dir(NAME DIR LIBS...): every DIR/*_test.cpp into one executable NAME.
function(g2u_add_gtest_dir name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main g2u_warnings)
  target_compile_definitions(${name} PRIVATE
    G2U_SOURCE_DIR="${CMAKE_SOURCE_DIR}" G2U_BROAD_DIR="${G2U_SHARED_DIR}/broad"
    G2U_BINARY="$<TARGET_FILE:g2u>")
  add_dependencies(${name} g2u)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

g2u_add_gtest_dir(g2u_pipeline_tests pipeline g2u_pipeline)
g2u_add_gtest_dir(g2u_accuracy_tests accuracy g2u_pipeline g2u_app)
g2u_add_gtest_dir(g2u_firmware_tests firmware g2u_pipeline g2u_fw_core)
if(TARGET g2u_web_assets)
  g2u_add_gtest_dir(g2u_web_tests web g2u_web_assets)
  # the Vite output the library embedded (web/CMakeLists.txt), to compare the embedded bytes with
  target_compile_definitions(g2u_web_tests PRIVATE G2U_WEB_DIST="${G2U_WEB_DIST}")
endif()
# The dashboard: vitest (client logic) and the browser end-to-end test (exit 77 = skip: no chromium).
find_program(G2U_NPM_FOR_TESTS npm)
find_program(G2U_NODE_FOR_TESTS node)
if(G2U_NPM_FOR_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/web/package.json)
  add_test(NAME web_vitest COMMAND ${G2U_NPM_FOR_TESTS} --prefix ${CMAKE_SOURCE_DIR}/web run test)
  set_tests_properties(web_vitest PROPERTIES TIMEOUT 300)
endif()
if(G2U_NODE_FOR_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/dashboard_e2e.mjs)
  add_test(NAME web_e2e COMMAND ${G2U_NODE_FOR_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/e2e/dashboard_e2e.mjs --g2u $<TARGET_FILE:g2u>)
  set_tests_properties(web_e2e PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       ENVIRONMENT "G2U_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts")
endif()
g2u_add_gtest_dir(g2u_sim_tests sim g2u_uavsim)
g2u_add_gtest_dir(g2u_uav_tests uav g2u_mavlink)
g2u_add_gtest_dir(g2u_storage_tests storage g2u_storage)
g2u_add_gtest_dir(g2u_glove_tests glove g2u_glove g2u_pipeline)
g2u_add_gtest_dir(g2u_app_tests app g2u_app g2u_glove)
g2u_add_gtest_dir(g2u_api_tests api g2u_http g2u_api_json)

# The stale-glove ramp against a simulated Wi-Fi link (simulated time, prints figures; not a timing
# benchmark, so not in g2u_bench): docs/performance.md "Stale glove over Wi-Fi". The ctest runs one
# simulated minute and fails when a goal is missed.
add_executable(g2u_wifi_gap_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/wifi_gap_harness.cpp)
target_include_directories(g2u_wifi_gap_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(g2u_wifi_gap_bench PRIVATE g2u_app g2u_glove g2u_pipeline g2u_warnings)
add_test(NAME wifi_gap_bench_check COMMAND g2u_wifi_gap_bench --minutes 1 --check)
set_tests_properties(wifi_gap_bench_check PROPERTIES TIMEOUT 300)

# The latency floor scripts/bench-latency measures the console against (docs/performance.md).
add_executable(g2u_udp_relay ${CMAKE_CURRENT_SOURCE_DIR}/bench/udp_relay.cpp)
target_include_directories(g2u_udp_relay PRIVATE ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_udp_relay PRIVATE g2u_mavlink g2u_warnings)

# libFuzzer targets of every parser that reads outside bytes (the sanitizer build only: scripts/fuzz).
if(G2U_SANITIZE)
  add_subdirectory(fuzz)
endif()

# Per-folder CMake hooks (cross-checks, system tests) where a folder needs more than gtest.
foreach(sub crosscheck system)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

if(G2U_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_bench.cpp)
  if(bench_sources)
    add_executable(g2u_bench ${bench_sources})
    target_include_directories(g2u_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(g2u_bench PRIVATE g2u_pipeline g2u_storage benchmark::benchmark_main g2u_warnings)
    target_link_libraries(g2u_bench PRIVATE g2u_mavlink)
    target_link_libraries(g2u_bench PRIVATE g2u_uavsim)
    target_link_libraries(g2u_bench PRIVATE g2u_app)  # estimator bench reads BROAD via app/imu_csv
    target_link_libraries(g2u_bench PRIVATE g2u_glove)  # pipeline bench: the virtual glove's datagrams
    target_compile_definitions(g2u_bench PRIVATE G2U_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               G2U_BROAD_DIR="${G2U_SHARED_DIR}/broad")
  endif()
endif()
