# The dashboard: `npm run build` (the API types generated from docs/openapi.json, then Vite) into the
# build tree when web sources or the API document change, then every file of the bundle embedded
# into the static library g2u_web_assets (web/embed/web_assets.hpp), so g2u serves it from inside
# the binary. No npm: a warning, an empty table, and g2u needs --web-root.
find_program(G2U_NPM npm)
if(NOT G2U_NPM)
  message(WARNING "npm not found: the dashboard is not embedded (g2u serve needs --web-root)")
  set(G2U_NPM "")
endif()

file(GLOB_RECURSE G2U_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
list(FILTER G2U_WEB_SOURCES EXCLUDE REGEX "\\.test\\.ts$")
# src/generated/ is written by the build itself (npm run gen:types, from docs/openapi.json)
list(FILTER G2U_WEB_SOURCES EXCLUDE REGEX "/src/generated/")
set(G2U_WEB_DIST ${CMAKE_CURRENT_BINARY_DIR}/dist)
set(G2U_WEB_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cpp)

add_custom_command(
  OUTPUT ${G2U_WEB_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DNPM=${G2U_NPM} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DDIST=${G2U_WEB_DIST}
          -DOUT=${G2U_WEB_GENERATED} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/build_web.cmake
  DEPENDS ${G2U_WEB_SOURCES}
          ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${CMAKE_CURRENT_SOURCE_DIR}/vite.config.ts
          ${CMAKE_CURRENT_SOURCE_DIR}/tsconfig.json ${CMAKE_CURRENT_SOURCE_DIR}/embed/build_web.cmake
          ${CMAKE_SOURCE_DIR}/docs/openapi.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Building the dashboard (vite) and embedding it"
  VERBATIM)

add_library(g2u_web_assets STATIC ${CMAKE_CURRENT_SOURCE_DIR}/embed/web_assets.cpp ${G2U_WEB_GENERATED})
target_include_directories(g2u_web_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/embed)
target_link_libraries(g2u_web_assets PRIVATE g2u_warnings)
# the generated literal is data, not code: no optimisation needed, keeps the compile fast
set_source_files_properties(${G2U_WEB_GENERATED} PROPERTIES COMPILE_OPTIONS "-O0;-w")
# where the bundle lands, for a dev run of g2u serve --web-root
set(G2U_WEB_DIST ${G2U_WEB_DIST} PARENT_SCOPE)
