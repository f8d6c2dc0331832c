# SPDX-License-Identifier: Apache-2.0
# The camera plugins' sources, tested directly through their *_impl libraries (no Qt), and
# the vision rig running on them.
add_executable(test_camera_sources test_camera_sources.cpp)
target_link_libraries(test_camera_sources PRIVATE camera_synthetic_impl camera_file_impl camera_v4l2_impl
  GTest::gtest GTest::gtest_main)
target_compile_definitions(test_camera_sources PRIVATE WB_RESOURCE_DIR="${WB_RESOURCE_DIR}")
wb_warnings(test_camera_sources)
set(WB_CAMERA_TEST_ENV "")
if(WB_SANITIZE MATCHES "address")
  # OpenCV's video backends leak inside plugins they unload again: a stack LeakSanitizer cannot
  # name or suppress. Everything else AddressSanitizer checks stays on.
  set(WB_CAMERA_TEST_ENV ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1")
endif()
gtest_discover_tests(test_camera_sources PROPERTIES LABELS core ${WB_CAMERA_TEST_ENV} DISCOVERY_TIMEOUT 60)
