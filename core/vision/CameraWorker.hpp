// SPDX-License-Identifier: Apache-2.0
#pragma once
// One camera's thread: pull a frame from its source, mask the arm at its current pose, run
// the scene pipeline and publish the result into one-slot mailboxes (one the fusion takes,
// one a viewer peeks at). Never waits on its readers; a stalled source stalls only itself.
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "vision/CameraSource.hpp"
#include "vision/Frame.hpp"
#include "vision/ScenePipeline.hpp"

namespace wb::vision {

struct CameraResult {
  Frame frame;
  Camera camera;  ///< the calibration this frame was processed with (scaled for a binned mode)
  std::vector<Blob> blobs;
  cv::Mat armMask;                   ///< 255 where the arm is (masked out)
  cv::Mat edges;                     ///< Scharr edge magnitude (8 bit), when overlays ask for it
  cv::Mat change;                    ///< the objects before blobs (255)
  std::vector<cv::Point2f> corners;  ///< FAST corners, when overlays ask for them
  StageTimes times;
  double processSeconds = 0;  ///< mask + pipeline + overlays
};

struct CameraStats {
  std::uint64_t frames = 0, dropped = 0;
  double fps = 0;        ///< measured over the last half second
  double processMs = 0;  ///< the last frame's processing time
  bool running = false;
  std::string error;  ///< why it stopped (or the last frame it refused), empty if fine
};

class CameraWorker {
 public:
  /// `scene` gives the arm's pose for the mask; `camera` the calibration at its own size.
  CameraWorker(std::unique_ptr<CameraSource> source, Camera camera, const model::RobotModel& robot,
               std::shared_ptr<const SharedScene> scene, PipelineOptions pipeline = {});
  ~CameraWorker();
  CameraWorker(const CameraWorker&) = delete;
  CameraWorker& operator=(const CameraWorker&) = delete;

  /// Open the source and start the thread; false and the source's message if it cannot open.
  [[nodiscard]] bool start(std::string& error);
  void stop();
  bool running() const { return running_.load(); }

  /// The calibration as configured (a result's own `camera` holds the one it was seen with).
  const Camera& camera() const { return configured_; }
  std::string describe() const { return source_->describe(); }
  Mailbox<CameraResult>& forFusion() { return fusionBox_; }
  /// The newest result for a viewer (does not take it from the fusion).
  bool latest(CameraResult& out) const { return viewBox_.peek(out); }
  CameraStats stats() const;

  /// The next frame becomes the background (an operator's "the cell is empty now").
  void requestBackground() { wantBackground_ = true; }
  /// Compute the edge and corner overlays (costs time; off unless a viewer shows them).
  void setOverlays(bool edges, bool corners) {
    wantEdges_ = edges;
    wantCorners_ = corners;
  }

 private:
  void run();
  [[nodiscard]] bool prepare(const cv::Mat& bgr, std::string& error);

  std::unique_ptr<CameraSource> source_;
  const Camera configured_;
  Camera camera_;  // the worker thread's own: scaled when the source delivers a binned mode
  std::shared_ptr<const SharedScene> scene_;
  SyntheticScene silhouette_;  // only its arm mask is used: where the model puts the links
  ScenePipeline pipeline_;
  Mailbox<CameraResult> fusionBox_, viewBox_;
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_{false}, wantBackground_{false}, wantEdges_{false}, wantCorners_{false};
  mutable std::mutex statsMutex_;
  CameraStats stats_;
};

/// The calibration for a frame of another size of the same sensor (binned modes keep the
/// aspect ratio): K scaled; false if the aspect ratio differs.
bool scaleCamera(const Camera& c, int width, int height, Camera& out);

}  // namespace wb::vision
