# SPDX-License-Identifier: Apache-2.0
# Install rules: `cmake --install build --prefix P` lays out an installed tree that runs on its
# own (the programs find their data and plugins relative to themselves, see core/util and
# app/CameraPlugins.cpp):
#   P/bin/{workbench,workbench-cli,melfa-sim}
#   P/lib/<arch>/tracking-workbench/plugins/libwb_camera_*.so
#   P/share/tracking-workbench/{robots,presets,cameras,io,programs,sessions}
#   P/share/applications, P/share/icons/hicolor, P/share/metainfo, P/share/man/man1
#   P/share/doc/tracking-workbench (README, docs, LICENSE, THIRD-PARTY, screenshots)
include(GNUInstallDirs)

install(TARGETS workbench-cli melfa-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY resources/robots resources/presets resources/cameras resources/io resources/programs resources/sessions
        DESTINATION ${CMAKE_INSTALL_DATADIR}/tracking-workbench)
install(FILES README.md LICENSE THIRD-PARTY.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(DIRECTORY resources/screenshots DESTINATION ${CMAKE_INSTALL_DOCDIR}/resources)

if(WB_BUILD_GUI)
  install(TARGETS workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS camera_synthetic camera_file camera_v4l2 LIBRARY DESTINATION ${WB_PLUGIN_INSTALL_SUBDIR})
  install(FILES packaging/tracking-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES packaging/tracking-workbench.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  foreach(size 16 32 48 64 128 256)
    install(FILES packaging/icons/tracking-workbench-${size}.png DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
            RENAME tracking-workbench.png)
  endforeach()
  configure_file(packaging/io.github.trackingworkbench.TrackingWorkbench.metainfo.xml
                 ${CMAKE_BINARY_DIR}/packaging/io.github.trackingworkbench.TrackingWorkbench.metainfo.xml @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/packaging/io.github.trackingworkbench.TrackingWorkbench.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
endif()

# Man pages from each program's own --help and --version (help2man), so they cannot drift.
find_program(WB_HELP2MAN help2man)
if(WB_HELP2MAN)
  set(programs workbench-cli melfa-sim)
  if(WB_BUILD_GUI)
    list(APPEND programs workbench)
  endif()
  set(pages "")
  foreach(prog ${programs})
    set(page ${CMAKE_BINARY_DIR}/man/${prog}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
              ${WB_HELP2MAN} --no-info "--name=${WB_MAN_NAME_${prog}}" --output=${page} $<TARGET_FILE:${prog}>
      DEPENDS ${prog}
      COMMENT "Man page ${prog}.1" VERBATIM)
    list(APPEND pages ${page})
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (bash scripts/go.sh installs it)")
endif()

# The Debian package: `bash scripts/go.sh package` (cpack in the build tree). Depends come
# from the real shared-library dependencies (dpkg-shlibdeps).
install(FILES packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tracking-workbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The Tracking Workbench authors")
set(CPACK_PACKAGE_CONTACT "The Tracking Workbench authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "High-accuracy trajectory tracking workbench for industrial robot arms")
set(CPACK_PACKAGE_DESCRIPTION
    "A desktop workbench (Qt, VTK, Qwt) and a headless CLI for trajectory tracking on the MELFA RV-2F, the Stanford arm, the IRp-6 and the Puma 560: kinematics, dynamics, trajectories, a real-time engine for a simulated arm or a MELFA controller, controllers and NMPC, vision, identification and the encoder buses; melfa-sim emulates the controller.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
include(CPack)
