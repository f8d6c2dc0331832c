// SPDX-License-Identifier: Apache-2.0
#include "vision/Background.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>

namespace wb::vision {

bool parseBackgroundMethod(const std::string& name, BackgroundMethod& out) {
  if (name == "scharr-diff") out = BackgroundMethod::ScharrDiff;
  else if (name == "diff") out = BackgroundMethod::Diff;
  else if (name == "running-average") out = BackgroundMethod::RunningAverage;
  else if (name == "mog2") out = BackgroundMethod::Mog2;
  else return false;
  return true;
}

const char* backgroundMethodName(BackgroundMethod m) {
  switch (m) {
    case BackgroundMethod::ScharrDiff: return "scharr-diff";
    case BackgroundMethod::Diff: return "diff";
    case BackgroundMethod::RunningAverage: return "running-average";
    case BackgroundMethod::Mog2: return "mog2";
  }
  return "?";
}

BackgroundModel::BackgroundModel(BackgroundOptions opt) : opt_(opt) {}
BackgroundModel::~BackgroundModel() = default;
BackgroundModel::BackgroundModel(BackgroundModel&&) noexcept = default;
BackgroundModel& BackgroundModel::operator=(BackgroundModel&&) noexcept = default;

cv::Mat BackgroundModel::scharrEdges(const cv::Mat& bgr) {
  EdgeBuffers b;
  return scharrEdges(bgr, b).clone();
}

const cv::Mat& BackgroundModel::scharrEdges(const cv::Mat& bgr, EdgeBuffers& b) {
  // Per colour channel, the strongest of the three: an object as bright as the table in
  // grey (red on green) still has edges in its colour.
  cv::Scharr(bgr, b.dx, CV_16S, 1, 0);
  cv::Scharr(bgr, b.dy, CV_16S, 0, 1);
  cv::convertScaleAbs(b.dx, b.ax, 1.0 / 16);  // Scharr's kernel sums to 16 per side
  cv::convertScaleAbs(b.dy, b.ay, 1.0 / 16);
  cv::addWeighted(b.ax, 0.5, b.ay, 0.5, 0, b.sum);
  if (b.sum.channels() == 1) return b.sum;
  cv::split(b.sum, b.ch);
  cv::max(b.ch[0], b.ch[1], b.out);
  cv::max(b.out, b.ch[2], b.out);
  return b.out;
}

cv::Mat BackgroundModel::maxChannel(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat ch[3], out;
  cv::split(m, ch);
  cv::max(ch[0], ch[1], out);
  cv::max(out, ch[2], out);
  return out;
}

void BackgroundModel::learn(const cv::Mat& bgr) {
  size_ = bgr.size();
  switch (opt_.method) {
    case BackgroundMethod::ScharrDiff: edges_ = scharrEdges(bgr); break;  // a copy: buf_ is reused
    case BackgroundMethod::Diff: grey_ = bgr.clone(); break;
    case BackgroundMethod::RunningAverage: bgr.convertTo(average_, CV_32FC3); break;
    case BackgroundMethod::Mog2: {
      mog2_ = cv::createBackgroundSubtractorMOG2(500, 16, false);
      mog2_->setVarMin(opt_.mog2VarMin);
      mog2_->setVarInit(std::max(15.0, opt_.mog2VarMin));
      cv::Mat fg;
      for (int i = 0; i < 20; ++i) mog2_->apply(bgr, fg, -1);  // the empty scene, as if seen for a while
      break;
    }
  }
}

cv::Mat BackgroundModel::apply(const cv::Mat& bgr) {
  cv::Mat& out = out_;
  if (!ready() || bgr.size() != size_) return cv::Mat::zeros(bgr.size(), CV_8UC1);
  switch (opt_.method) {
    case BackgroundMethod::ScharrDiff: {
      cv::absdiff(scharrEdges(bgr, buf_), edges_, diff_);
      cv::threshold(diff_, out, opt_.edgeThreshold, 255, cv::THRESH_BINARY);
      break;
    }
    case BackgroundMethod::Diff: {
      cv::absdiff(bgr, grey_, diff_);  // per channel, the largest: colour changes count too
      cv::threshold(maxChannel(diff_), out, opt_.greyThreshold, 255, cv::THRESH_BINARY);
      break;
    }
    case BackgroundMethod::RunningAverage: {
      average_.convertTo(grey_, CV_8UC3);
      cv::absdiff(bgr, grey_, diff_);
      cv::threshold(maxChannel(diff_), out, opt_.greyThreshold, 255, cv::THRESH_BINARY);
      cv::bitwise_not(out, still_);
      cv::accumulateWeighted(bgr, average_, opt_.averageRate, still_);  // objects do not become background
      break;
    }
    case BackgroundMethod::Mog2: mog2_->apply(bgr, out, opt_.mog2Rate); break;
  }
  return out;
}

}  // namespace wb::vision
