#include "landmarks/stereo_calibration.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace comap::master::landmarks {

bool find_chessboard(const cv::Mat& grey, const ChessboardSpec& spec,
                     std::vector<cv::Point2f>& corners) {
  corners.clear();
  const bool found =
      cv::findChessboardCorners(grey, spec.inner_corners, corners,
                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!found) return false;
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

StereoCalibration calibrate_stereo(const std::vector<cv::Mat>& left,
                                   const std::vector<cv::Mat>& right, const ChessboardSpec& spec) {
  if (left.size() != right.size() || left.empty())
    throw std::invalid_argument("calibrate_stereo: need equally many left and right images");
  StereoCalibration c;
  c.pairs_total = static_cast<int>(left.size());
  c.image_size = left.front().size();
  std::vector<cv::Point3f> board;
  for (int y = 0; y < spec.inner_corners.height; ++y)
    for (int x = 0; x < spec.inner_corners.width; ++x)
      board.emplace_back(static_cast<float>(x * spec.square_size),
                         static_cast<float>(y * spec.square_size), 0.0f);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  for (std::size_t i = 0; i < left.size(); ++i) {
    if (left[i].size() != c.image_size || right[i].size() != c.image_size)
      throw std::invalid_argument("calibrate_stereo: images of different sizes");
    std::vector<cv::Point2f> a, b;
    if (!find_chessboard(left[i], spec, a) || !find_chessboard(right[i], spec, b)) continue;
    object.push_back(board);
    pl.push_back(a);
    pr.push_back(b);
  }
  c.pairs_found = static_cast<int>(object.size());
  if (c.pairs_found < 3)
    throw std::invalid_argument("calibrate_stereo: the board was found in fewer than 3 pairs");

  std::vector<cv::Mat> rv, tv;
  c.K1 = cv::Mat::eye(3, 3, CV_64F);
  c.K2 = cv::Mat::eye(3, 3, CV_64F);
  c.rms_left = cv::calibrateCamera(object, pl, c.image_size, c.K1, c.D1, rv, tv);
  c.rms_right = cv::calibrateCamera(object, pr, c.image_size, c.K2, c.D2, rv, tv);
  c.rms_stereo = cv::stereoCalibrate(
      object, pl, pr, c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, c.E, c.F,
      cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
  c.baseline = cv::norm(c.T);

  // Epipolar check: rectified corners of each pair share their rows.
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < pl.size(); ++i) {
    std::vector<cv::Point2f> ul, ur;
    cv::undistortPoints(pl[i], ul, c.K1, c.D1, c.R1, c.P1);
    cv::undistortPoints(pr[i], ur, c.K2, c.D2, c.R2, c.P2);
    for (std::size_t k = 0; k < ul.size(); ++k, ++n) sum += std::abs(ul[k].y - ur[k].y);
  }
  c.mean_epipolar_error = n ? sum / n : 0.0;
  return c;
}

void rectify_pair(const StereoCalibration& c, const cv::Mat& left, const cv::Mat& right,
                  cv::Mat& left_rectified, cv::Mat& right_rectified) {
  cv::Mat m1x, m1y, m2x, m2y;
  cv::initUndistortRectifyMap(c.K1, c.D1, c.R1, c.P1, c.image_size, CV_16SC2, m1x, m1y);
  cv::initUndistortRectifyMap(c.K2, c.D2, c.R2, c.P2, c.image_size, CV_16SC2, m2x, m2y);
  cv::remap(left, left_rectified, m1x, m1y, cv::INTER_LINEAR);
  cv::remap(right, right_rectified, m2x, m2y, cv::INTER_LINEAR);
}

std::vector<std::string> read_image_list(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot read the image list");
  const cv::FileNode list = fs.getFirstTopLevelNode();
  if (list.type() != cv::FileNode::SEQ)
    throw std::runtime_error(path + ": the first node is not a list of image names");
  std::vector<std::string> names;
  for (const auto& item : list) names.push_back(static_cast<std::string>(item));
  return names;
}

void load_calibration_images(const std::string& list_path, std::vector<cv::Mat>& left,
                             std::vector<cv::Mat>& right) {
  const auto names = read_image_list(list_path);
  if (names.size() % 2 != 0)
    throw std::runtime_error(list_path + ": an odd number of images (need left, right pairs)");
  const auto slash = list_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : list_path.substr(0, slash + 1);
  left.clear();
  right.clear();
  for (std::size_t i = 0; i < names.size(); ++i) {
    cv::Mat img = cv::imread(dir + names[i], cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw std::runtime_error(dir + names[i] + ": cannot read the image");
    (i % 2 == 0 ? left : right).push_back(img);
  }
}

}  // namespace comap::master::landmarks
