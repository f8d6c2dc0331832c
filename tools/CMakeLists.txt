# SPDX-License-Identifier: Apache-2.0
add_subdirectory(workbench-cli)
add_subdirectory(melfa-sim)
