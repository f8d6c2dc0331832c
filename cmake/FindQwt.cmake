# SPDX-License-Identifier: Apache-2.0
# FindQwt: Debian's libqwt-qt5-dev ships headers in /usr/include/qwt and libqwt-qt5 but no
# CMake package. Defines the imported target Qwt::Qwt.
find_path(QWT_INCLUDE_DIR qwt_plot.h PATH_SUFFIXES qwt qwt-qt5 qt5/qwt)
if(WB_QT6)
  set(_qwt_names qwt-qt6 qwt)
else()
  set(_qwt_names qwt-qt5 qwt)
endif()
find_library(QWT_LIBRARY NAMES ${_qwt_names})
if(QWT_INCLUDE_DIR AND EXISTS ${QWT_INCLUDE_DIR}/qwt_global.h)
  file(STRINGS ${QWT_INCLUDE_DIR}/qwt_global.h _qwt_ver REGEX "define[ \t]+QWT_VERSION_STR")
  string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" Qwt_VERSION "${_qwt_ver}")
endif()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Qwt REQUIRED_VARS QWT_LIBRARY QWT_INCLUDE_DIR VERSION_VAR Qwt_VERSION)
if(Qwt_FOUND AND NOT TARGET Qwt::Qwt)
  add_library(Qwt::Qwt UNKNOWN IMPORTED)
  set_target_properties(Qwt::Qwt PROPERTIES IMPORTED_LOCATION ${QWT_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${QWT_INCLUDE_DIR})
endif()
mark_as_advanced(QWT_INCLUDE_DIR QWT_LIBRARY)
