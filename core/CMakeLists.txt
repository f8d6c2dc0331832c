# SPDX-License-Identifier: Apache-2.0
# wb_core: plain C++17 + Eigen + nlohmann-json. No Qt, VTK or Qwt here (tests/layering checks).
add_library(wb_core STATIC
  math/Rotation.cpp
  model/RobotModel.cpp
  model/RobotLoader.cpp
  model/Urdf.cpp
  kinematics/ForwardKinematics.cpp
  kinematics/Jacobian.cpp
  kinematics/Singularity.cpp
  kinematics/SphericalWristIk.cpp
  kinematics/DlsIk.cpp
  kinematics/InverseKinematics.cpp
  kinematics/BiasAcceleration.cpp
  dynamics/NewtonEuler.cpp
  dynamics/MassMatrix.cpp
  dynamics/EulerLagrange.cpp
  dynamics/Actuation.cpp
  dynamics/ForwardDynamics.cpp
  dynamics/FeedbackLinearization.cpp
  sim/Integrator.cpp
  sim/Plant.cpp
  sim/IntegratorComparison.cpp
  trajectory/CartesianPath.cpp
  trajectory/Knots.cpp
  trajectory/JointTrajectory.cpp
  trajectory/ErrorAnalysis.cpp
  trajectory/Preset.cpp
  trajectory/Study.cpp
  trajectory/JointMove.cpp
  engine/Clock.cpp
  engine/TimingStats.cpp
  engine/Status.cpp
  engine/Safety.cpp
  engine/FollowTrajectory.cpp
  engine/JogController.cpp
  engine/Engine.cpp
  engine/MoveTo.cpp
  control/Gains.cpp
  control/IndependentJointPid.cpp
  control/ModelBasedControllers.cpp
  control/Riccati.cpp
  control/Lqr.cpp
  control/TrackingSimulation.cpp
  control/ControllerComparison.cpp
  control/Regressor.cpp
  control/SlotineLi.cpp
  control/PdNeural.cpp
  nmpc/Powell.cpp
  nmpc/Penalty.cpp
  nmpc/Horizon.cpp
  nmpc/Predictor.cpp
  nmpc/Sphere.cpp
  nmpc/NmpcCost.cpp
  nmpc/LevenbergMarquardt.cpp
  nmpc/Nmpc.cpp
  nmpc/NmpcController.cpp
  nmpc/NmpcTorque.cpp
  nmpc/ObstacleExperiment.cpp
  nmpc/HorizonExperiment.cpp
  nmpc/ControllerRun.cpp
  link/ControllerEmulator.cpp
  link/SimulatedLink.cpp
  link/MelfaPacket.cpp
  link/Monitor.cpp
  util/SearchPath.cpp
  link/IoBank.cpp
  link/UdpSocket.cpp
  link/MelfaLink.cpp
  link/LinkFactory.cpp
  engine/BareLoop.cpp
  record/CsvRecorder.cpp
  record/SampleDrain.cpp
)
target_include_directories(wb_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
# URDF import (urdfdom; its errors arrive through console_bridge).
find_package(urdfdom REQUIRED)
target_link_libraries(wb_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE nlohmann_json::nlohmann_json urdfdom::urdfdom_model
  ${console_bridge_LIBRARIES})
target_include_directories(wb_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(wb_core PRIVATE WB_RESOURCE_DIR="${WB_RESOURCE_DIR}" WB_VERSION="${PROJECT_VERSION}")
set_target_properties(wb_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
wb_warnings(wb_core)
# sin and cos of one angle fuse into one sincos call only when they need not set errno.
target_compile_options(wb_core PRIVATE -fno-math-errno $<$<CONFIG:Release,RelWithDebInfo>:-O3>)

# wb_encoder: the RV-2F encoder bus (frames, stream parser, turn counting).
add_library(wb_encoder STATIC encoder/EncoderFrame.cpp encoder/StreamParser.cpp encoder/Capture.cpp encoder/SerialPort.cpp
  encoder/EncoderMonitor.cpp)
target_link_libraries(wb_encoder PUBLIC wb_core Threads::Threads)
target_include_directories(wb_encoder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
wb_warnings(wb_encoder)

# wb_ident: system identification of the axes (polynomial models, PEM, the neural model,
# data files, excitation on the simulated controller).
add_library(wb_ident STATIC
  ident/Polynomial.cpp
  ident/PolyModel.cpp
  ident/Estimation.cpp
  ident/Validation.cpp
  ident/Dataset.cpp
  ident/Excitation.cpp
  ident/NeuralModel.cpp
  ident/PhysicalIdentification.cpp
)
target_link_libraries(wb_ident PUBLIC wb_core)
target_compile_options(wb_ident PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
wb_warnings(wb_ident)

# wb_vision: the only part of core that links OpenCV (camera models and files, triangulation,
# the image pipeline).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d video objdetect)
add_library(wb_vision STATIC
  vision/Camera.cpp
  vision/CameraFile.cpp
  vision/Triangulation.cpp
  vision/SyntheticScene.cpp
  vision/ScenePipeline.cpp
  vision/Fusion.cpp
  vision/Background.cpp
  vision/Calibration.cpp
  vision/CameraSource.cpp
  vision/Operators.cpp
  vision/Surf.cpp
  vision/CameraWorker.cpp
  vision/VisionRig.cpp
)
target_include_directories(wb_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wb_vision PUBLIC wb_core ${OpenCV_LIBS})
target_compile_definitions(wb_vision PRIVATE WB_RESOURCE_DIR="${WB_RESOURCE_DIR}")
wb_warnings(wb_vision)
