# SPDX-License-Identifier: Apache-2.0
# -DWB_SANITIZE=address,undefined (or thread): the whole build instrumented, for
# scripts/sanitize.sh and the asan-ubsan / tsan presets. Optimised lightly (-O1), with line
# tables for the reports' stack traces (-g1: half the compile time of -g), and with
# assertions kept (no NDEBUG), so Eigen's own checks run too; EIGEN_RUNTIME_NO_MALLOC lets
# the allocation tests forbid Eigen allocations inside their measured regions.
set(WB_SANITIZE "" CACHE STRING "Sanitizers for the whole build: address,undefined or thread (empty: none)")
if(WB_SANITIZE)
  if(NOT WB_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "WB_SANITIZE='${WB_SANITIZE}': want address,undefined, address, undefined or thread")
  endif()
  add_compile_options(-fsanitize=${WB_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${WB_SANITIZE})
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
  foreach(config DEBUG RELWITHDEBINFO RELEASE)
    set(CMAKE_C_FLAGS_${config} "-O1 -g1")
    set(CMAKE_CXX_FLAGS_${config} "-O1 -g1")
  endforeach()
endif()
