add_executable(workbench-cli main.cpp CliSupport.cpp KinematicsCommands.cpp DynamicsCommands.cpp TrajectoryCommands.cpp EngineCommands.cpp ControlCommands.cpp)
target_link_libraries(workbench-cli PRIVATE wb_core CLI11::CLI11 nlohmann_json::nlohmann_json)
wb_warnings(workbench-cli)
