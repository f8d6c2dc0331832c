# SPDX-License-Identifier: Apache-2.0
# Core: plain C++17 + Eigen (+ nlohmann-json, urdfdom, OpenCV in vision). No Qt, VTK or Qwt
# here (core/qt is the bridge). One library per folder; target_link_libraries below is the
# allowed dependency graph, drawn in docs/ARCHITECTURE.md. A build-time check (CheckLayers.cmake)
# fails the build when a folder includes a header of one it does not depend on.
find_package(Threads REQUIRED)
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
find_library(WB_TINYXML_LIBRARY tinyxml REQUIRED)  # urdfdom's own XML parser (libtinyxml-dev)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d video objdetect)

set(WB_CORE_LIBRARIES "")
# wb_core_library(<folder> <sources...>): wb_<folder>, a static library of core/<folder>.
function(wb_core_library folder)
  add_library(wb_${folder} STATIC ${ARGN})
  target_include_directories(wb_${folder} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(wb_${folder} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # sin and cos of one angle fuse into one sincos call only when they need not set errno.
  target_compile_options(wb_${folder} PRIVATE -fno-math-errno)
  if(NOT WB_SANITIZE)
    target_compile_options(wb_${folder} PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
  endif()
  wb_warnings(wb_${folder})
  set(WB_CORE_LIBRARIES ${WB_CORE_LIBRARIES} ${folder} PARENT_SCOPE)
endfunction()
# Header-only folders.
function(wb_core_headers folder)
  add_library(wb_${folder} INTERFACE)
  target_include_directories(wb_${folder} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  set(WB_CORE_LIBRARIES ${WB_CORE_LIBRARIES} ${folder} PARENT_SCOPE)
endfunction()

# ---- foundations
wb_core_headers(concurrency)           # LatestValue, SpscRing: lock-free hand-overs between threads
target_link_libraries(wb_concurrency INTERFACE Threads::Threads)
wb_core_library(util util/Printable.cpp util/ProcessStats.cpp util/SearchPath.cpp util/Statistics.cpp util/TextFile.cpp)
target_compile_definitions(wb_util PRIVATE WB_RESOURCE_DIR="${WB_RESOURCE_DIR}")
wb_core_library(math math/Rotation.cpp)
target_link_libraries(wb_math PUBLIC Eigen3::Eigen)
wb_core_headers(world)                 # what the cameras publish and the NMPC avoids
target_link_libraries(wb_world INTERFACE wb_concurrency)

# ---- the arm
wb_core_library(model model/RobotModel.cpp model/RobotLoader.cpp model/RobotSpec.cpp model/ToolSpec.cpp model/UrdfImport.cpp
  model/UrdfExport.cpp model/MeshFile.cpp)
target_link_libraries(wb_model PUBLIC wb_math wb_util PRIVATE nlohmann_json::nlohmann_json urdfdom::urdfdom_model
  ${console_bridge_LIBRARIES} assimp::assimp ${WB_TINYXML_LIBRARY})
target_include_directories(wb_model PRIVATE ${urdfdom_INCLUDE_DIRS})
wb_core_library(kinematics kinematics/ForwardKinematics.cpp kinematics/Jacobian.cpp kinematics/Singularity.cpp
  kinematics/SphericalWristIk.cpp kinematics/DlsIk.cpp kinematics/InverseKinematics.cpp kinematics/BiasAcceleration.cpp)
target_link_libraries(wb_kinematics PUBLIC wb_model)
wb_core_library(dynamics dynamics/NewtonEuler.cpp dynamics/MassMatrix.cpp dynamics/EulerLagrange.cpp dynamics/Actuation.cpp
  dynamics/ForwardDynamics.cpp dynamics/FeedbackLinearization.cpp dynamics/DynamicsDerivatives.cpp)
target_link_libraries(wb_dynamics PUBLIC wb_kinematics)
wb_core_library(sim sim/Integrator.cpp sim/Plant.cpp sim/IntegratorComparison.cpp)
target_link_libraries(wb_sim PUBLIC wb_dynamics)
wb_core_library(trajectory trajectory/CartesianPath.cpp trajectory/Knots.cpp trajectory/JointTrajectory.cpp
  trajectory/ErrorAnalysis.cpp trajectory/Preset.cpp trajectory/Study.cpp trajectory/JointMove.cpp)
target_link_libraries(wb_trajectory PUBLIC wb_kinematics PRIVATE nlohmann_json::nlohmann_json)

# ---- the real-time side
wb_core_library(link link/ControllerEmulator.cpp link/SimulatedLink.cpp link/MelfaPacket.cpp link/Monitor.cpp
  link/IoBank.cpp link/IoNames.cpp link/UdpSocket.cpp link/MelfaLink.cpp link/LinkFactory.cpp)
target_link_libraries(wb_link PUBLIC wb_sim PRIVATE nlohmann_json::nlohmann_json)
wb_core_library(engine engine/Clock.cpp engine/TimingStats.cpp engine/Status.cpp engine/Safety.cpp
  engine/FollowTrajectory.cpp engine/JogMotion.cpp engine/Engine.cpp engine/MoveTo.cpp engine/BareLoop.cpp
  engine/TrajectoryRun.cpp)
target_link_libraries(wb_engine PUBLIC wb_link wb_trajectory wb_concurrency)
wb_core_library(record record/CsvRecorder.cpp record/SampleDrain.cpp record/Recording.cpp record/RecordingSummary.cpp
                record/RecordingCut.cpp record/ReplayIndex.cpp)
target_link_libraries(wb_record PUBLIC wb_engine PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(wb_record PRIVATE WB_VERSION="${PROJECT_VERSION}")
wb_core_library(program program/Program.cpp program/ProgramFile.cpp program/TimeScaling.cpp program/PathPiece.cpp
  program/SettleEstimate.cpp program/Planner.cpp program/ProgramRun.cpp
  program/MelfaBasic.cpp)
target_link_libraries(wb_program PUBLIC wb_engine PRIVATE nlohmann_json::nlohmann_json)
wb_core_library(session session/SessionFile.cpp)  # what a person set up, kept in a file
target_link_libraries(wb_session PUBLIC wb_trajectory PRIVATE nlohmann_json::nlohmann_json)
wb_core_library(encoder encoder/EncoderFrame.cpp encoder/StreamParser.cpp encoder/Capture.cpp encoder/SerialPort.cpp
  encoder/EncoderMonitor.cpp)
target_link_libraries(wb_encoder PUBLIC wb_model wb_concurrency)

# ---- control and studies
wb_core_library(control control/Gains.cpp control/IndependentJointPid.cpp control/ModelBasedControllers.cpp
  control/Riccati.cpp control/Lqr.cpp control/TrackingSimulation.cpp control/ControllerComparison.cpp
  control/Regressor.cpp control/SlotineLi.cpp control/PdNeural.cpp)
target_link_libraries(wb_control PUBLIC wb_sim wb_trajectory)
wb_core_library(nmpc nmpc/Powell.cpp nmpc/Ddp.cpp nmpc/Penalty.cpp nmpc/Horizon.cpp nmpc/Predictor.cpp nmpc/Sphere.cpp
  nmpc/NmpcCost.cpp nmpc/LevenbergMarquardt.cpp nmpc/Nmpc.cpp nmpc/NmpcMotion.cpp nmpc/NmpcTorque.cpp
  nmpc/ObstacleExperiment.cpp nmpc/HorizonExperiment.cpp nmpc/LiveNmpc.cpp nmpc/ArmMpcProblem.cpp nmpc/ArmMpc.cpp)
target_link_libraries(wb_nmpc PUBLIC wb_control wb_engine wb_world)
wb_core_library(study study/ControllerRun.cpp)
target_link_libraries(wb_study PUBLIC wb_nmpc)
wb_core_library(ident ident/Polynomial.cpp ident/PolyModel.cpp ident/Estimation.cpp ident/Validation.cpp ident/Dataset.cpp
  ident/Excitation.cpp ident/NeuralModel.cpp ident/PhysicalIdentification.cpp ident/Workflow.cpp)
target_link_libraries(wb_ident PUBLIC wb_control wb_link PRIVATE nlohmann_json::nlohmann_json)

# ---- vision: the only part of core that links OpenCV
wb_core_library(vision vision/Camera.cpp vision/CameraFile.cpp vision/Triangulation.cpp vision/SyntheticScene.cpp
  vision/ScenePipeline.cpp vision/OutlineCircle.cpp vision/SilhouetteSphere.cpp vision/Fusion.cpp vision/Background.cpp vision/Calibration.cpp vision/CameraSource.cpp
  vision/Operators.cpp vision/Surf.cpp vision/CameraWorker.cpp vision/VisionRig.cpp vision/SceneFile.cpp
  vision/SceneLighting.cpp)
target_include_directories(wb_vision PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wb_vision PUBLIC wb_kinematics wb_world ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)

# wb_core: everything but vision, for the programs and tests that use much of it.
add_library(wb_core INTERFACE)
target_link_libraries(wb_core INTERFACE wb_study wb_record wb_ident wb_encoder wb_program wb_session)

# ---- the layers, checked on every build
# The folders a library may include from: itself and what it links, transitively.
function(wb_allowed_folders target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(deps ${t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(deps ${t} LINK_LIBRARIES)
    endif()
    foreach(d ${deps})
      if(d MATCHES "^wb_" AND TARGET ${d})
        list(APPEND todo ${d})
      endif()
    endforeach()
  endwhile()
  list(TRANSFORM seen REPLACE "^wb_" "")
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(stamps "")
foreach(folder ${WB_CORE_LIBRARIES})
  wb_allowed_folders(wb_${folder} allowed)
  string(REPLACE ";" "," allowed "${allowed}")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  set(stamp ${CMAKE_CURRENT_BINARY_DIR}/layers/${folder}.ok)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DFOLDER=${folder} "-DALLOWED=${allowed}" -DSTAMP=${stamp}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckLayers.cmake
    DEPENDS ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/CheckLayers.cmake
    COMMENT "Checking that core/${folder} includes only what wb_${folder} links")
  list(APPEND stamps ${stamp})
endforeach()
add_custom_target(wb_core_layers ALL DEPENDS ${stamps})
foreach(folder ${WB_CORE_LIBRARIES})
  add_dependencies(wb_${folder} wb_core_layers)
endforeach()
