// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cameras of the cell and their fusion: one worker thread per camera and one fusion
// thread. A fusion round starts when every camera has refreshed its one-slot mailbox, or
// when the timeout passes (a stalled camera does not stop the others); the fused objects go
// to the engine's NMPC through a latest-value buffer and to viewers as a snapshot.
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "world/ObstacleFeed.hpp"
#include "vision/CameraWorker.hpp"
#include "vision/Fusion.hpp"

namespace wb::vision {

struct RigOptions {
  double timeout = 0.1;  ///< s a fusion round waits for a slow camera
  double margin = 0.01;  ///< m added to every radius handed to the NMPC
  FusionOptions fusion;
};

struct RigSnapshot {
  std::vector<FusedObject> objects;
  std::uint64_t rounds = 0;
  std::uint64_t timeouts = 0;  ///< rounds that ran without every camera
  double fusionMs = 0;         ///< the last round's fusion time
  double periodMs = 0;         ///< the last interval between rounds
  double jitterMs = 0;         ///< std dev of that interval over the recent rounds
};

class VisionRig {
 public:
  VisionRig(const model::RobotModel& robot, RigOptions opt = {});
  ~VisionRig();
  VisionRig(const VisionRig&) = delete;
  VisionRig& operator=(const VisionRig&) = delete;

  /// The arm's pose and (for synthetic sources) the obstacles in the cell.
  std::shared_ptr<SharedScene> scene() { return scene_; }
  /// Add a camera (before start, or after stop).
  void addCamera(std::unique_ptr<CameraSource> source, Camera camera, PipelineOptions pipeline = {});
  /// Start every camera and the fusion; cameras that cannot open are reported in `error`
  /// (one line each) and left stopped. False if fewer than two cameras run.
  [[nodiscard]] bool start(std::string& error);
  void stop();
  bool running() const { return running_.load(); }

  int cameraCount() const { return static_cast<int>(workers_.size()); }
  CameraWorker& camera(int i) { return *workers_[static_cast<std::size_t>(i)]; }
  const CameraWorker& camera(int i) const { return *workers_[static_cast<std::size_t>(i)]; }
  /// What the engine's NMPC reads (its one reader).
  std::shared_ptr<world::ObstacleFeed> feed() const { return feed_; }
  RigSnapshot snapshot() const;

 private:
  void fuseLoop();

  const model::RobotModel& robot_;
  RigOptions opt_;
  std::shared_ptr<SharedScene> scene_ = std::make_shared<SharedScene>();
  std::vector<std::unique_ptr<CameraWorker>> workers_;
  std::shared_ptr<world::ObstacleFeed> feed_ = std::make_shared<world::ObstacleFeed>();
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_{false};
  mutable std::mutex snapMutex_;
  RigSnapshot snap_;
};

}  // namespace wb::vision
