# SPDX-License-Identifier: Apache-2.0
# wb_warnings(target): the project's warning set, applied to our own targets only.
function(wb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
endfunction()
