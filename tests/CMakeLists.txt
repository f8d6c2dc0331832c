find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(core)
if(WB_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(integration)

# Fuzz target of the packet decoder (10^6 packets; also runnable by hand with a count and seed).
add_executable(fuzz_melfa_packet fuzz/fuzz_melfa_packet.cpp)
target_link_libraries(fuzz_melfa_packet PRIVATE wb_core)
wb_warnings(fuzz_melfa_packet)
add_test(NAME fuzz_melfa_packet COMMAND fuzz_melfa_packet 1000000 1)
set_tests_properties(fuzz_melfa_packet PROPERTIES LABELS fuzz)
