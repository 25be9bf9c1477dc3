# Glove2UAV glove firmware: the ESP-IDF (v5.2) application shell around firmware/core.
# Build: see firmware/README.md (idf.py set-target esp32 && idf.py menuconfig && idf.py build).
cmake_minimum_required(VERSION 3.16)
include($ENV{IDF_PATH}/tools/cmake/project.cmake)
project(g2u_glove)
