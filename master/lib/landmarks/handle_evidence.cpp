#include "landmarks/handle_evidence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

namespace comap::master::landmarks {

namespace {

// The outline moved 2.5 px towards its centre (corners farther than 5 px from it).
std::vector<cv::Point2f> shrunk_outline(const std::array<cv::Point2f, 4>& quad) {
  std::vector<cv::Point2f> poly(quad.begin(), quad.end());
  cv::Point2f centre(0, 0);
  for (const auto& p : poly) centre += p * 0.25f;
  for (auto& p : poly) {
    const cv::Point2f d = centre - p;
    const float n = std::sqrt(d.dot(d));
    if (n > 5) p += d * (2.5f / n);
  }
  return poly;
}

struct HandleWindow {
  cv::Rect rect;
  double f = 0.0;  // pixels per metre at the lever's depth
};

// Where the lever would be beside the left (0) or right (1) vertical edge, if it is worth
// looking at there.
std::optional<HandleWindow> handle_window(const std::array<Eigen::Vector3d, 4>& k, int side,
                                          const camera::StereoCamera& cam, const ClassModel& model,
                                          double gain, const cv::Size& image) {
  const Eigen::Vector3d& bottom = side == 0 ? k[3] : k[2];
  const Eigen::Vector3d& top = side == 0 ? k[0] : k[1];
  const Eigen::Vector3d& other = side == 0 ? k[2] : k[3];
  const Eigen::Vector3d up = (top - bottom).normalized();
  const Eigen::Vector3d in = (other - bottom).normalized();
  const Eigen::Vector3d p = bottom + up * model.handle_height + in * model.handle_inset;
  if (p.z() <= 0.1) return std::nullopt;
  const double f = cam.fx / p.z();
  // The lever must stand out of the noise, which a dark frame's exposure gain raises: its
  // absence says nothing when it would be thinner than 1.5 px, times the gain.
  if (0.024 * f < 1.5 * gain) return std::nullopt;
  const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
  const int hw = std::max(4, static_cast<int>(0.13 * f));
  const int hh = std::max(3, static_cast<int>(0.07 * f));
  const cv::Rect win(static_cast<int>(u) - hw, static_cast<int>(v) - hh, 2 * hw + 1, 2 * hh + 1);
  if ((win & cv::Rect(0, 0, image.width, image.height)) != win) return std::nullopt;
  return HandleWindow{win, f};
}

// The window's pixels after a 3x3 mean, which of them lie on the face, and their colours.
struct FacePixels {
  cv::Mat smooth, inside;
  std::vector<cv::Vec3b> values;
};

FacePixels face_pixels(const cv::Mat& bgr, const cv::Rect& win,
                       const std::vector<cv::Point2f>& poly) {
  FacePixels face;
  cv::blur(bgr(win), face.smooth, cv::Size(3, 3), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  face.inside = cv::Mat(win.size(), CV_8U, cv::Scalar(0));
  face.values.reserve(static_cast<std::size_t>(win.area()));
  for (int y = 0; y < win.height; ++y) {
    const cv::Vec3b* row = face.smooth.ptr<cv::Vec3b>(y);
    for (int x = 0; x < win.width; ++x)
      if (cv::pointPolygonTest(
              poly, cv::Point2f(static_cast<float>(x + win.x), static_cast<float>(y + win.y)),
              false) > 0) {
        face.inside.at<std::uint8_t>(y, x) = 255;
        face.values.push_back(row[x]);
      }
  }
  return face;
}

// The face pixels that stand out of its median colour, edges and folds through the window
// removed.
cv::Mat standing_out(const FacePixels& face, double gain) {
  const std::vector<cv::Vec3b>& values = face.values;
  int median[3];
  std::vector<int> channel(values.size());
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < values.size(); ++i) channel[i] = values[i][c];
    auto mid = channel.begin() + static_cast<std::ptrdiff_t>(channel.size() / 2);
    std::nth_element(channel.begin(), mid, channel.end());
    median[c] = *mid;
  }
  auto deviation = [&](const cv::Vec3b& v) {
    return std::abs(v[0] - median[0]) + std::abs(v[1] - median[1]) + std::abs(v[2] - median[2]);
  };
  std::vector<int> dev(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) dev[i] = deviation(values[i]);
  auto dmid = dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2);
  std::nth_element(dev.begin(), dmid, dev.end());
  // Noise alone gives a median L1 deviation of about 2.4 sigma over three channels.
  const double threshold = std::max(3.0 * std::max(1, *dmid), 30.0 / gain);
  const cv::Size size = face.inside.size();
  cv::Mat outlier(size, CV_8U, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      if (face.inside.at<std::uint8_t>(y, x) &&
          deviation(face.smooth.at<cv::Vec3b>(y, x)) > threshold)
        outlier.at<std::uint8_t>(y, x) = 255;
  // Columns standing out over most of their height are an edge or a fold running through
  // the window (an oblique face's outline), not the lever: drop them.
  for (int x = 0; x < size.width; ++x) {
    int in = 0, out = 0;
    for (int y = 0; y < size.height; ++y) {
      in += face.inside.at<std::uint8_t>(y, x) != 0;
      out += outlier.at<std::uint8_t>(y, x) != 0;
    }
    if (in > 0 && out > 0.7 * in)
      for (int y = 0; y < size.height; ++y) outlier.at<std::uint8_t>(y, x) = 0;
  }
  // A face's outline runs through the window as a thin vertical line of mixed pixels:
  // an opening across three columns removes it where it touches the lever, which is
  // horizontal and wider.
  cv::morphologyEx(outlier, outlier, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 1)));
  return outlier;
}

// The lever: one compact, flat blob, 12 cm by 2.4 cm, its 5 cm depth seen from above or
// below, grown by the 3x3 mean.
bool lever_blob(const cv::Mat& outlier, double f) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(outlier, labels, stats, centroids, 8);
  const double expected = 0.12 * f * 0.024 * f;
  const double max_height = 0.045 * f + 5.0;
  for (int c = 1; c < n; ++c) {
    const int area = stats.at<int>(c, cv::CC_STAT_AREA);
    const int w = stats.at<int>(c, cv::CC_STAT_WIDTH), h = stats.at<int>(c, cv::CC_STAT_HEIGHT);
    if (area >= std::max(3.0, 0.15 * expected) && h <= max_height && w >= 0.4 * h) return true;
  }
  return false;
}

}  // namespace

HandleEvidence handle_evidence(const cv::Mat& bgr, const std::array<cv::Point2f, 4>& quad,
                               const std::array<Eigen::Vector3d, 4>& k,
                               const camera::StereoCamera& cam, const ClassModel& model,
                               double gain, const std::array<bool, 2>& side_unseen) {
  const std::vector<cv::Point2f> poly = shrunk_outline(quad);
  int sides_examined = 0;
  for (int side = 0; side < 2; ++side) {
    if (side_unseen[side]) continue;
    const auto win = handle_window(k, side, cam, model, gain, bgr.size());
    if (!win) continue;
    const FacePixels face = face_pixels(bgr, win->rect, poly);
    if (static_cast<int>(face.values.size()) < win->rect.area() / 3) continue;  // off the face
    ++sides_examined;
    if (lever_blob(standing_out(face, gain), win->f)) return HandleEvidence::seen;
  }
  return sides_examined == 2 ? HandleEvidence::absent : HandleEvidence::unknown;
}

const char* handle_rejection(HandleEvidence evidence, const std::array<bool, 4>& unseen) {
  if (evidence == HandleEvidence::absent) return "no handle";
  if (evidence == HandleEvidence::unknown && unseen[3] && (unseen[0] || unseen[1]))
    return "too little seen";
  return nullptr;
}

}  // namespace comap::master::landmarks
