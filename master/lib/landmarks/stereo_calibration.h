#pragma once
// Stereo calibration from chessboard pairs (OpenCV calibrateCamera, stereoCalibrate,
// stereoRectify) and the reading of OpenCV's image list files. Only
// `read_image_list` and `load_calibration_images` touch files.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace comap::master::landmarks {

struct ChessboardSpec {
  cv::Size inner_corners{9, 6};
  double square_size = 1.0;  // any unit; the baseline comes out in it
};

struct StereoCalibration {
  cv::Size image_size;
  int pairs_found = 0;  // pairs where both boards were found
  int pairs_total = 0;
  cv::Mat K1, D1, K2, D2;                  // intrinsics and distortion
  cv::Mat R, T, E, F;                      // right camera from left
  double rms_left = 0.0, rms_right = 0.0;  // per-camera reprojection RMS (px)
  double rms_stereo = 0.0;                 // stereoCalibrate's RMS (px)
  cv::Mat R1, R2, P1, P2, Q;               // rectification
  double baseline = 0.0;                   // |T| in square units
  double mean_epipolar_error = 0.0;        // |y_left - y_right| after rectification (px)
};

// Finds the inner corners (sub-pixel refined). False when the board is not seen whole.
bool find_chessboard(const cv::Mat& grey, const ChessboardSpec& spec,
                     std::vector<cv::Point2f>& corners);

// Throws std::invalid_argument when fewer than 3 pairs show the board in both images.
StereoCalibration calibrate_stereo(const std::vector<cv::Mat>& left,
                                   const std::vector<cv::Mat>& right, const ChessboardSpec& spec);

// Rectifies one pair with a calibration (maps computed on the fly).
void rectify_pair(const StereoCalibration& calibration, const cv::Mat& left, const cv::Mat& right,
                  cv::Mat& left_rectified, cv::Mat& right_rectified);

// The file names of an OpenCV image list (`<imagelist>` of a FileStorage XML/YAML), as
// written in the file. Throws std::runtime_error when the file cannot be read.
std::vector<std::string> read_image_list(const std::string& path);

// Reads the list's images as grey, alternating left, right, from the list's directory.
void load_calibration_images(const std::string& list_path, std::vector<cv::Mat>& left,
                             std::vector<cv::Mat>& right);

}  // namespace comap::master::landmarks
