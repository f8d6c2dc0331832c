add_subdirectory(workbench-cli)
add_subdirectory(melfa-sim)
