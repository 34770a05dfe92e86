#pragma once
// The quadrilateral of a region mask: the outline points of each side (the first and last
// mask pixel of every row for the left and right sides, of every column for the top and
// bottom, leaving out an eighth at either end, where the sides round into each other) get
// a robust line each (weighted least squares, three passes; after each the weights are 1
// within 1.5 px of the line, 1.5 / distance up to 4 px, 0 beyond), and the corners are where
// neighbouring lines meet. A mask whose sides cannot all be
// fitted gets its bounding box.
#include <array>
#include <opencv2/core.hpp>

namespace comap::master::landmarks {

// The quadrilateral (TL, TR, BR, BL) of a CV_8U `mask` whose top-left pixel is at `origin`
// of the image. `off_line` (left, right, top, bottom) receives each side's share of outline
// points more than 3.5 px off its line: a straight side has almost none.
std::array<cv::Point2f, 4> mask_quad(const cv::Mat& mask, const cv::Point& origin,
                                     std::array<double, 4>* off_line = nullptr);

}  // namespace comap::master::landmarks
