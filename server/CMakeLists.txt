# The console: the pure pipeline library, the I/O adapters and the g2u executable.
#
# Sources are collected per folder (CONFIGURE_DEPENDS re-globs on build): one folder, one library,
# so a new stage is a new file pair and nothing else.

# Pure pipeline stages (no clock, socket, log or database).
file(GLOB G2U_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
add_library(g2u_pipeline STATIC ${G2U_PIPELINE_SOURCES})
target_include_directories(g2u_pipeline PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(g2u_pipeline PUBLIC g2u_fw_core PRIVATE Eigen3::Eigen simdjson::simdjson PkgConfig::SODIUM g2u_warnings)

# Helpers the adapters share (standard library and POSIX only).
add_library(g2u_common STATIC common/secret_file.cpp)
target_include_directories(g2u_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(g2u_common PRIVATE g2u_warnings)

add_subdirectory(api)

# The application: subcommands and main.
file(GLOB G2U_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
list(FILTER G2U_APP_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(g2u_app STATIC ${G2U_APP_SOURCES})
target_include_directories(g2u_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(g2u_app PUBLIC G2U_VERSION="${PROJECT_VERSION}")
target_link_libraries(g2u_app PUBLIC g2u_pipeline PRIVATE g2u_common nlohmann_json::nlohmann_json PkgConfig::SODIUM g2u_warnings)

add_executable(g2u app/main.cpp)
target_link_libraries(g2u PRIVATE g2u_app g2u_warnings)

# MAVLink v2 codec and ground-station protocol (standard library only).
add_subdirectory(uav/mavlink)

# The simulated multicopter and its world.
add_subdirectory(uav/sim)

# The virtual glove (synthetic IMUs, scenarios, the asio host board) for glove-sim and serve --sim-glove.
add_subdirectory(glove)
target_link_libraries(g2u_app PRIVATE g2u_glove)

# Session recording to SQLite and the review queries.
add_subdirectory(storage)

# The UAV links on the event loop (sim and MAVLink adapters).
file(GLOB G2U_LINK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uav/*.cpp)
add_library(g2u_links STATIC ${G2U_LINK_SOURCES})
target_include_directories(g2u_links PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(g2u_links PUBLIC g2u_uavsim g2u_mavlink g2u_pipeline g2u_asio PRIVATE g2u_common g2u_warnings)

# The ROS 1 link (optional: built without ROS when roscpp is absent; docs/ros.md).
add_subdirectory(uav/ros)
target_link_libraries(g2u_app PRIVATE g2u_ros)
# --ros-publish: the glove as ROS topics (docs/ros.md).
add_subdirectory(ros_publish)
target_link_libraries(g2u_app PRIVATE g2u_ros_publish)

# The console's services, all linked into the application.
target_compile_definitions(g2u_app PRIVATE G2U_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
target_link_libraries(g2u_app PUBLIC g2u_links g2u_storage g2u_http g2u_ws g2u_api_json g2u_asio
                      PRIVATE g2u_web_assets)
