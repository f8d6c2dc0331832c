# SPDX-License-Identifier: Apache-2.0
# wb_core_qt: the Qt Core bridge between the plain-C++ core and the GUI.
add_library(wb_core_qt STATIC ArmStateSource.cpp ArmStateSource.hpp EngineController.cpp EngineController.hpp
  Logging.cpp Logging.hpp)
set_target_properties(wb_core_qt PROPERTIES AUTOMOC ON)
target_include_directories(wb_core_qt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wb_core_qt PUBLIC wb_core Qt::Core)
wb_warnings(wb_core_qt)
