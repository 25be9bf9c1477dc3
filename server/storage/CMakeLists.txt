# Session recording to SQLite and the review queries (library g2u_storage).
find_package(ZLIB REQUIRED)
file(GLOB G2U_STORAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(g2u_storage STATIC ${G2U_STORAGE_SOURCES})
target_include_directories(g2u_storage PUBLIC ${CMAKE_SOURCE_DIR}/server ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(g2u_storage
  PUBLIC g2u_pipeline nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE SQLite::SQLite3 ZLIB::ZLIB g2u_warnings)
