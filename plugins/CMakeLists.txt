# SPDX-License-Identifier: Apache-2.0
# Camera sources as Qt plugins (docs/ARCHITECTURE.md): each a static *_impl library of plain core
# sources, tested directly, and a thin module holding the factory that QPluginLoader finds
# in ${CMAKE_BINARY_DIR}/plugins (next to app/: the workbench looks in ../plugins).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
set(WB_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins CACHE INTERNAL "where the plugin modules are built")

function(wb_camera_plugin kind impl_sources module_source)
  add_library(camera_${kind}_impl STATIC ${impl_sources})
  target_include_directories(camera_${kind}_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/camera_${kind} ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(camera_${kind}_impl PUBLIC wb_vision ${OpenCV_LIBS})
  wb_warnings(camera_${kind}_impl)
  if(NOT WB_BUILD_GUI)
    return()
  endif()
  add_library(camera_${kind} MODULE ${module_source})
  set_target_properties(camera_${kind} PROPERTIES AUTOMOC ON LIBRARY_OUTPUT_DIRECTORY ${WB_PLUGIN_DIR} PREFIX "libwb_")
  target_link_libraries(camera_${kind} PRIVATE camera_${kind}_impl wb_core_qt Qt::Core)
  wb_warnings(camera_${kind})
endfunction()

wb_camera_plugin(synthetic camera_synthetic/SyntheticSource.cpp camera_synthetic/SyntheticPlugin.cpp)
wb_camera_plugin(file camera_file/FileSource.cpp camera_file/FilePlugin.cpp)
wb_camera_plugin(v4l2 camera_v4l2/V4l2Source.cpp camera_v4l2/V4l2Plugin.cpp)
