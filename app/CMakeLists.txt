add_library(wb_app STATIC MainWindow.cpp MainWindow.hpp)
set_target_properties(wb_app PROPERTIES AUTOMOC ON)
target_include_directories(wb_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wb_app PUBLIC wb_widgets wb_core_qt)
wb_warnings(wb_app)

add_executable(workbench main.cpp)
target_link_libraries(workbench PRIVATE wb_app)
wb_warnings(workbench)
