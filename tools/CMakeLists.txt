add_subdirectory(workbench-cli)
