# Cross-checks against independent implementations in node (npm packages from scripts/setup).
find_program(NODE_EXECUTABLE node REQUIRED)
set(G2U_CROSSCHECK_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# g2u_add_node_test(NAME SCRIPT [ARGS...]): runs node SCRIPT ARGS with G2U_BINARY in the environment.
function(g2u_add_node_test name script)
  add_test(NAME ${name} COMMAND ${NODE_EXECUTABLE} ${G2U_CROSSCHECK_DIR}/${script} ${ARGN}
           WORKING_DIRECTORY ${G2U_CROSSCHECK_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "G2U_BINARY=$<TARGET_FILE:g2u>;G2U_BROAD_DIR=${G2U_SHARED_DIR}/broad;G2U_BUILD_DIR=${CMAKE_BINARY_DIR}"
    SKIP_RETURN_CODE 77)
endfunction()

# Tests are added below, one line each.
# MAVLink codec vs node-mavlink: frames both ways (tests/crosscheck/mavlink_vectors.cpp).
add_executable(g2u_mavlink_vectors mavlink_vectors.cpp)
target_link_libraries(g2u_mavlink_vectors PRIVATE g2u_mavlink nlohmann_json::nlohmann_json g2u_warnings)
g2u_add_node_test(mavlink_crosscheck mavlink_crosscheck.mjs $<TARGET_FILE:g2u_mavlink_vectors>)
g2u_add_node_test(crosscheck_ahrs_madgwick ahrs_madgwick.mjs)
