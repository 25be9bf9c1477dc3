# The simulated multicopter and its world (pure: no clock, socket or log; files only in the loader).
file(GLOB G2U_UAVSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(g2u_uavsim STATIC ${G2U_UAVSIM_SOURCES})
target_link_libraries(g2u_uavsim PUBLIC g2u_pipeline PRIVATE nlohmann_json::nlohmann_json g2u_warnings)
