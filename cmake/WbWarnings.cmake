# SPDX-License-Identifier: Apache-2.0
# wb_warnings(target): the project's warning set, applied to our own targets only.
# With -DWB_WERROR=ON (the `dev` preset) every such warning is an error.
function(wb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(WB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
