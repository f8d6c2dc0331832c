<?xml version="1.0" encoding="UTF-8"?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<component type="desktop-application">
  <id>io.github.trackingworkbench.TrackingWorkbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>Apache-2.0</project_license>
  <name>Tracking Workbench</name>
  <summary>High-accuracy trajectory tracking on industrial robot arms</summary>
  <description>
    <p>
      A desktop workbench for trajectory tracking on industrial robot arms: the Mitsubishi MELFA
      RV-2F, the Stanford arm, the IRp-6 and the Puma 560. A 3D arm view, trajectory
      approximation and its errors, a real-time engine driving a simulated arm or a MELFA
      controller, jogging with an E-STOP nothing can block, tracking controllers and NMPC,
      cameras that find obstacles, system identification and the arm's encoder buses.
    </p>
    <p>
      After W. Zwonarz's doctoral thesis at AGH University of Science and Technology, Kraków,
      on high-accuracy trajectory tracking of industrial manipulators.
    </p>
  </description>
  <launchable type="desktop-id">tracking-workbench.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <provides>
    <binary>workbench</binary>
    <binary>workbench-cli</binary>
    <binary>melfa-sim</binary>
  </provides>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-15"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
