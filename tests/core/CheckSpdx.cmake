# SPDX-License-Identifier: Apache-2.0
# Every source file of ours says its licence on its first line (SPDX identifier).
# Run as: cmake -DSOURCE_DIR=... -P CheckSpdx.cmake
set(missing "")
file(GLOB_RECURSE files
  ${SOURCE_DIR}/core/*.cpp ${SOURCE_DIR}/core/*.hpp ${SOURCE_DIR}/widgets/*.cpp ${SOURCE_DIR}/widgets/*.hpp
  ${SOURCE_DIR}/app/*.cpp ${SOURCE_DIR}/app/*.hpp ${SOURCE_DIR}/plugins/*.cpp ${SOURCE_DIR}/plugins/*.hpp
  ${SOURCE_DIR}/tools/*.cpp ${SOURCE_DIR}/tools/*.hpp ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.hpp
  ${SOURCE_DIR}/bench/*.cpp ${SOURCE_DIR}/bench/*.hpp)
list(LENGTH files n)
if(n LESS 100)
  message(FATAL_ERROR "spdx: only ${n} sources found under ${SOURCE_DIR}")
endif()
foreach(f ${files})
  file(STRINGS ${f} first LIMIT_COUNT 1)
  if(NOT first MATCHES "SPDX-License-Identifier: Apache-2.0")
    list(APPEND missing ${f})
  endif()
endforeach()
if(missing)
  string(REPLACE ";" "\n  " missing "${missing}")
  message(FATAL_ERROR "sources without an SPDX licence line:\n  ${missing}")
endif()
message(STATUS "spdx: ${n} sources carry their licence")
