# The shell's sources plus the portable firmware core compiled as part of this component
# (one implementation, two boards: the host build compiles the same files into g2u_fw_core).
file(GLOB G2U_FW_CORE_SOURCES ${CMAKE_CURRENT_LIST_DIR}/../../core/src/*.cpp)
idf_component_register(
  SRCS "app_main.cpp" "gy91.cpp" "net.cpp" "board_io.cpp" ${G2U_FW_CORE_SOURCES}
  INCLUDE_DIRS "." "../../core/include"
  REQUIRES driver esp_timer esp_wifi esp_netif esp_event nvs_flash esp_adc lwip mbedtls)
target_compile_options(${COMPONENT_LIB} PRIVATE -std=gnu++17)
