# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
# C as well as C++: VTK's exported targets reference MPI::MPI_C.
project(TrackingWorkbench VERSION 0.1.0 LANGUAGES C CXX)

option(WB_QT6 "Build the GUI against Qt 6 (needs Qwt >= 6.2 and VTK built on Qt 6)" OFF)
option(WB_BUILD_GUI "Build the Qt workbench, widgets and their tests" ON)
option(WB_BUILD_BENCH "Build benchmarks against Orocos KDL when available" ON)
option(WB_WERROR "Treat compiler warnings in our own targets as errors (wb_warnings)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Camera sources are Qt plugin modules that link the static core libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# Line tables only (-g1) in the default build: stack traces and a debugger's backtrace keep
# file and line, and the Eigen-heavy files compile in half the time of a full -g (measured:
# 22 s against 43 s for the largest test). A build tree whose flags were set by hand keeps them.
foreach(lang C CXX)
  if(CMAKE_${lang}_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
    set(CMAKE_${lang}_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags for RelWithDebInfo builds" FORCE)
  endif()
endforeach()

find_program(WB_CCACHE ccache)
if(WB_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${WB_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${WB_CCACHE})
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WbWarnings)
include(WbSanitize)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

set(WB_RESOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources)
# An installed workbench finds its camera plugins here, relative to its prefix.
if(CMAKE_LIBRARY_ARCHITECTURE)
  set(WB_PLUGIN_INSTALL_SUBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE}/tracking-workbench/plugins)
else()
  set(WB_PLUGIN_INSTALL_SUBDIR lib/tracking-workbench/plugins)
endif()

enable_testing()
add_subdirectory(core)
add_subdirectory(tools)
if(WB_BUILD_GUI)
  if(WB_QT6)
    find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets Svg Test)
  else()
    find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Svg Test)
  endif()
  add_subdirectory(core/qt)
endif()
# Camera sources: their plain libraries always, the Qt plugin modules with the GUI.
add_subdirectory(plugins)
if(WB_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(app)
endif()
if(WB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(tests)

# Installed layout and man pages (cmake/WbInstall.cmake).
set(CMAKE_INSTALL_DOCDIR share/doc/tracking-workbench CACHE PATH "README, docs and licences")
set(WB_MAN_NAME_workbench "desktop workbench for trajectory tracking on industrial robot arms")
set(WB_MAN_NAME_workbench-cli "headless commands of the Tracking Workbench")
set(WB_MAN_NAME_melfa-sim "emulator of a Mitsubishi MELFA controller's real-time UDP interface")
include(WbInstall)
