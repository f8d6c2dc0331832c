# SPDX-License-Identifier: Apache-2.0
add_executable(melfa-sim main.cpp FaultInjector.cpp)
target_link_libraries(melfa-sim PRIVATE wb_core CLI11::CLI11 nlohmann_json::nlohmann_json)
wb_warnings(melfa-sim)
target_compile_definitions(melfa-sim PRIVATE WB_VERSION="${PROJECT_VERSION}")
