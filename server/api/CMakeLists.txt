# HTTP routes' server and the WebSocket hub (JSON mapping, no console logic).

# websocketpp 0.8.2 does not compile as C++20 under GCC 12: its one translation unit is C++17.
add_library(g2u_ws STATIC ws_hub.cpp)
set_target_properties(g2u_ws PROPERTIES CXX_STANDARD 17)
target_include_directories(g2u_ws PUBLIC ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_ws PUBLIC g2u_asio PRIVATE websocketpp::websocketpp g2u_warnings)

add_library(g2u_http STATIC http_server.cpp access_policy.cpp)
target_include_directories(g2u_http PUBLIC ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_http PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json g2u_warnings)

# JSON mapping of the live state (plain data in, JSON out).
add_library(g2u_api_json STATIC snapshot_json.cpp)
target_include_directories(g2u_api_json PUBLIC ${CMAKE_SOURCE_DIR}/server ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(g2u_api_json PUBLIC nlohmann_json::nlohmann_json PRIVATE g2u_warnings)

# docs/openapi.json embedded in the binary for GET /api/openapi.json (server/api/openapi_route.cpp),
# regenerated whenever the document changes.
set(G2U_OPENAPI_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/openapi_data.cpp)
add_custom_command(
  OUTPUT ${G2U_OPENAPI_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/docs/openapi.json -DOUT=${G2U_OPENAPI_GENERATED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/docs/openapi.json ${CMAKE_CURRENT_SOURCE_DIR}/embed_openapi.cmake
  COMMENT "Embedding docs/openapi.json"
  VERBATIM)
target_sources(g2u_http PRIVATE openapi_route.cpp ${G2U_OPENAPI_GENERATED})
# the generated literal is data, not code: no optimisation needed, keeps the compile fast
set_source_files_properties(${G2U_OPENAPI_GENERATED} PROPERTIES COMPILE_OPTIONS "-O0;-w")
