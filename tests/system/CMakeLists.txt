# System tests: real g2u processes on loopback, driven by node's test runner (tests/system/*.test.mjs).
find_program(NODE_EXECUTABLE node REQUIRED)
file(GLOB G2U_SYSTEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.test.mjs)
foreach(test_file ${G2U_SYSTEM_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME system_${name} COMMAND ${NODE_EXECUTABLE} --test --test-reporter=spec ${test_file}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(system_${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "G2U_BINARY=$<TARGET_FILE:g2u>;G2U_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()

# docs/api.md's route and event tables are what scripts/gen-api-docs writes from docs/openapi.json.
add_test(NAME system_api_docs COMMAND ${NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/gen-api-docs --check)
