// Real images: OpenCV's chessboard stereo sample and the Middlebury aloe pair, from
// ../shared/data/stereo (see its README). Skipped when the data is not there.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "landmarks/dense_stereo.h"
#include "landmarks/stereo_calibration.h"

namespace comap::master::landmarks {
namespace stereo_real_test {

const std::string kStereo = std::string(COMAP_SHARED_DATA) + "/stereo";

#define REQUIRE_DATA(file)                                                   \
  if (!std::filesystem::exists(kStereo + "/" + file))                        \
  GTEST_SKIP() << "real stereo data not found at " << kStereo << "/" << file \
               << " (../shared/data/stereo from the OpenCV samples is needed)"

TEST(StereoCalibrationReal, ChessboardPairsCalibrateBelowHalfAPixel) {
  REQUIRE_DATA("stereo_calib.xml");
  std::vector<cv::Mat> left, right;
  load_calibration_images(kStereo + "/stereo_calib.xml", left, right);
  ASSERT_EQ(left.size(), 13u);
  const auto c = calibrate_stereo(left, right, ChessboardSpec{{9, 6}, 1.0});
  std::cout << "[ stereo   ] pairs " << c.pairs_found << "/" << c.pairs_total << " rms left "
            << c.rms_left << " right " << c.rms_right << " stereo " << c.rms_stereo << " baseline "
            << c.baseline << " squares, rectified row error " << c.mean_epipolar_error << " px\n";
  EXPECT_GE(c.pairs_found, 10);
  EXPECT_LT(c.rms_left, 0.5);
  EXPECT_LT(c.rms_right, 0.5);
  EXPECT_LT(c.rms_stereo, 0.8);
  EXPECT_LT(c.mean_epipolar_error, 0.5);
  EXPECT_GT(c.baseline, 1.0);  // the cameras stand a few squares apart
}

TEST(StereoCalibrationReal, ImageListErrorsAreClear) {
  EXPECT_THROW(read_image_list("/nonexistent/list.xml"), std::runtime_error);
}

TEST(StereoDenseReal, AloeDisparityAgainstGroundTruth) {
  REQUIRE_DATA("aloeGT.png");
  const cv::Mat l = cv::imread(kStereo + "/aloeL.jpg", cv::IMREAD_COLOR);
  const cv::Mat r = cv::imread(kStereo + "/aloeR.jpg", cv::IMREAD_COLOR);
  const cv::Mat gt = cv::imread(kStereo + "/aloeGT.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(l.empty() || r.empty() || gt.empty());
  ASSERT_EQ(l.size(), cv::Size(1282, 1110));
  ASSERT_EQ(gt.size(), l.size());
  double min_gt = 0, max_gt = 0;
  cv::minMaxLoc(gt, &min_gt, &max_gt, nullptr, nullptr, gt > 0);
  DenseStereoOptions o;
  o.scale = 1;
  // The search range a rig would be set up with: the scene's depth range plus a margin.
  o.min_disparity = static_cast<int>(min_gt) / 16 * 16;
  o.max_disparity = static_cast<int>(max_gt) + 16;
  o.block_size = 5;
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat d = compute_disparity(l, r, o);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double density = 0.0;
  const double within1 = share_within(d, gt, 1.0, &density);
  const double within2 = share_within(d, gt, 2.0);
  std::cout << "[ stereo   ] aloe " << l.cols << "x" << l.rows << " SGBM " << secs
            << " s: within 1 px " << within1 << ", within 2 px " << within2 << ", density "
            << density << " (of pixels with ground truth)\n";
  EXPECT_GT(within1, 0.75);
  EXPECT_GT(density, 0.85);
}

}  // namespace stereo_real_test
}  // namespace comap::master::landmarks
