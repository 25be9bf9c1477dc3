# The virtual glove: synthetic IMUs, scenarios, the I/O-free glove model (firmware core inside) and
# the asio host board used by `g2u glove-sim` and `g2u serve --sim-glove`. Uses only the value
# headers of include/g2u (no link to g2u_pipeline: the glove is the other end of the wire).
file(GLOB G2U_GLOVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(g2u_glove STATIC ${G2U_GLOVE_SOURCES})
target_include_directories(g2u_glove PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/server)
target_compile_definitions(g2u_glove PRIVATE G2U_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/data/scenarios")
target_link_libraries(g2u_glove PUBLIC g2u_fw_core g2u_asio
                      PRIVATE nlohmann_json::nlohmann_json g2u_warnings)
