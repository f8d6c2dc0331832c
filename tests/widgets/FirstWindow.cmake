# SPDX-License-Identifier: Apache-2.0
# The first window on real X screens of two sizes, with fresh settings: it opens inside the
# screen at 90 % of it; then a window sized by hand reopens at that size.
# Run as: cmake -DWORKBENCH=... -DWORK=... -P FirstWindow.cmake
find_program(XVFB_RUN xvfb-run REQUIRED)

function(png_size file out_w out_h)
  file(READ ${file} head OFFSET 16 LIMIT 8 HEX)
  string(SUBSTRING "${head}" 0 8 w)
  string(SUBSTRING "${head}" 8 8 h)
  math(EXPR w "0x${w}")
  math(EXPR h "0x${h}")
  set(${out_w} ${w} PARENT_SCOPE)
  set(${out_h} ${h} PARENT_SCOPE)
endfunction()

# Runs the workbench on a new X screen of `screen` (WxH) with HOME `home`; `shot` gets the PNG.
function(run_workbench screen home shot)
  file(MAKE_DIRECTORY ${home})
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env HOME=${home} XDG_CONFIG_HOME=${home}/.config QT_QPA_PLATFORM=xcb
            ${XVFB_RUN} -a -s "-screen 0 ${screen}x24" ${WORKBENCH} --robot rv2f --cameras none --screenshot ${shot} ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 90)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${shot})
    message(FATAL_ERROR "workbench on ${screen} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK})
foreach(screen 1920x1080 1366x768)
  string(REPLACE "x" ";" sw_sh ${screen})
  list(GET sw_sh 0 sw)
  list(GET sw_sh 1 sh)
  run_workbench(${screen} ${WORK}/home-${screen} ${WORK}/first-${screen}.png)
  png_size(${WORK}/first-${screen}.png w h)
  math(EXPR want_w "${sw} * 9 / 10")
  math(EXPR want_h "${sh} * 9 / 10")
  if(NOT w EQUAL want_w OR NOT h EQUAL want_h)
    message(FATAL_ERROR "first window on ${screen}: ${w}x${h}, want ${want_w}x${want_h} (90 % of the screen)")
  endif()
  message(STATUS "first window on ${screen}: ${w}x${h}")
endforeach()

# Restart: a window of 1000x700 reopens at 1000x700 (same settings, no --size).
run_workbench(1920x1080 ${WORK}/home-restart ${WORK}/sized.png --size 1000x700)
run_workbench(1920x1080 ${WORK}/home-restart ${WORK}/restarted.png)
png_size(${WORK}/restarted.png w h)
if(NOT w EQUAL 1000 OR NOT h EQUAL 700)
  message(FATAL_ERROR "restarted window: ${w}x${h}, want the saved 1000x700")
endif()
message(STATUS "restarted window: ${w}x${h}")
