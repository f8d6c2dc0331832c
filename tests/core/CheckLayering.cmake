# SPDX-License-Identifier: Apache-2.0
# Layer rule of docs/ARCHITECTURE.md: core/ (outside core/qt) includes no Qt, VTK or Qwt header;
# only core/vision includes OpenCV; widgets/ includes no OpenCV header; a camera plugin's
# sources (all but its *Plugin.cpp module) include no Qt header.
# Run as: cmake -DSOURCE_DIR=... -P CheckLayering.cmake
set(bad "")
set(include_of "^[ \t]*#[ \t]*include[ \t]*[<\"]")

# Files under `dir` (but not matching `skip`, when given) that include a header matching `what`.
function(forbid dir what skip)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${dir}/*.hpp ${SOURCE_DIR}/${dir}/*.cpp ${SOURCE_DIR}/${dir}/*.h)
  foreach(f ${files})
    if(skip AND f MATCHES "${skip}")
      continue()
    endif()
    file(STRINGS ${f} lines REGEX "${include_of}${what}")
    if(lines)
      list(APPEND bad "${f}: ${lines}")
    endif()
  endforeach()
  set(bad "${bad}" PARENT_SCOPE)
endfunction()

forbid(core "(Q[A-Za-z]+|qwt|vtk|Qt)" "/core/qt/")
forbid(core "opencv" "/core/vision/")
forbid(widgets "opencv" "")
forbid(plugins "(Q[A-Za-z]+|qt/)" "Plugin\\.cpp$")

file(GLOB_RECURSE core_files ${SOURCE_DIR}/core/*.hpp ${SOURCE_DIR}/core/*.cpp)
list(LENGTH core_files n_core)
if(n_core EQUAL 0)
  message(FATAL_ERROR "layering: no core sources found under ${SOURCE_DIR}/core")
endif()
if(bad)
  string(REPLACE ";" "\n  " bad "${bad}")
  message(FATAL_ERROR "layering violated:\n  ${bad}")
endif()
message(STATUS "layering: ${n_core} core files and the widgets and plugins clean")
