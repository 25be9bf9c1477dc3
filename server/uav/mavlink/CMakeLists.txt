# g2u_mavlink: MAVLink v2 codec, signing and the ground-station protocol (standard library and
# libsodium for the signatures' SHA-256; no I/O).
file(GLOB G2U_MAVLINK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(g2u_mavlink STATIC ${G2U_MAVLINK_SOURCES})
target_include_directories(g2u_mavlink PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_mavlink PRIVATE g2u_warnings PkgConfig::SODIUM)
