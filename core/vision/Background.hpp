// SPDX-License-Identifier: Apache-2.0
#pragma once
// Background removal for the moving-object stage, four ways:
//   scharr-diff     the thesis's: Scharr edges of the frame against the background's edges
//                   (robust to a change of lighting, which moves grey levels but not edges);
//   diff            frame difference against the background image (largest over B, G, R);
//   running-average a background that follows slow changes: B <- (1 - a) B + a I where no
//                   object is, objects where |I - B| exceeds the threshold (per channel);
//   mog2            OpenCV's Gaussian mixture per pixel (Zivkovic), learning as it runs.
// Each gives a binary mask (255 = changed) of the frame's size.
#include <opencv2/core.hpp>
#include <string>

namespace cv {
class BackgroundSubtractorMOG2;
}

namespace wb::vision {

enum class BackgroundMethod { ScharrDiff, Diff, RunningAverage, Mog2 };
/// "scharr-diff", "diff", "running-average", "mog2"; false if none of them.
[[nodiscard]] bool parseBackgroundMethod(const std::string& name, BackgroundMethod& out);
const char* backgroundMethodName(BackgroundMethod m);

struct BackgroundOptions {
  BackgroundMethod method = BackgroundMethod::ScharrDiff;
  double edgeThreshold = 12;  ///< scharr-diff: grey levels of edge difference
  double greyThreshold = 25;  ///< diff, running-average: levels of difference (largest over B, G, R)
  double averageRate = 0.05;  ///< running-average: a per frame
  double mog2Rate = 0.002;    ///< mog2: learning rate per frame while running
  double mog2VarMin = 9;      ///< mog2: floor of each Gaussian's variance (grey levels^2)
};

class BackgroundModel {
 public:
  explicit BackgroundModel(BackgroundOptions opt = {});
  ~BackgroundModel();
  BackgroundModel(BackgroundModel&&) noexcept;
  BackgroundModel& operator=(BackgroundModel&&) noexcept;
  /// The empty scene (BGR); replaces what was learnt.
  void learn(const cv::Mat& bgr);
  bool ready() const { return !size_.empty(); }
  cv::Size size() const { return size_; }
  /// The changed pixels of `bgr` (same size as the background), 255 = changed.
  cv::Mat apply(const cv::Mat& bgr);
  const BackgroundOptions& options() const { return opt_; }

  /// Scharr edge magnitude 0.5 |dI/dx| + 0.5 |dI/dy| of a BGR image (8 bit), per channel,
  /// the largest of the three.
  static cv::Mat scharrEdges(const cv::Mat& bgr);
  /// Per pixel the largest channel (8 bit).
  static cv::Mat maxChannel(const cv::Mat& m);

  /// Buffers of the edge filter, kept between frames: OpenCV reuses an output of the same
  /// size and type, so a running camera allocates (and page-faults) nothing per frame.
  struct EdgeBuffers {  // NOLINT(bugprone-reserved-identifier): names the implicit copy's index of ch[3]
    cv::Mat dx, dy, ax, ay, sum, ch[3], out;
  };
  static const cv::Mat& scharrEdges(const cv::Mat& bgr, EdgeBuffers& b);

 private:
  BackgroundOptions opt_;
  cv::Size size_;
  cv::Mat edges_, grey_, average_, diff_, out_, still_;
  EdgeBuffers buf_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> mog2_;
};

}  // namespace wb::vision
