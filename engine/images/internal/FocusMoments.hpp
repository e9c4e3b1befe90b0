#pragma once
// Private to engine/images (OpenCV inside): the steps of the focus score (Focus.hpp) that the
// shared-view comparison (SharedView.hpp) evaluates on part of a frame.
#include <array>
#include <opencv2/core.hpp>

#include "images/Focus.hpp"

namespace traverse::images::internal {

// Step 2: the grey frame, reduced by the smallest integer factor that fits `maxSide`.
cv::Mat reducedFrame(const GreyImage& grey, int maxSide);

// Step 3: the centred crop rectangle of a frame of `size`; empty when smaller than 3x3.
cv::Rect focusCrop(const cv::Size& size, double crop);

// Steps 4-5 up to the averaging: the cropped frame smoothed by `denoiseSigma`, its Hessian
// entries a = Ixx, b = Ixy, d = Iyy, and the six per-pixel products aa bb dd ab ad bd (CV_32F).
std::array<cv::Mat, 6> hessianProducts(const cv::Mat& cropped, double denoiseSigma);

// The six products averaged over `mask` (8-bit, same size; empty = everywhere).
std::array<double, 6> meanProducts(const std::array<cv::Mat, 6>& products,
                                   const cv::Mat& mask = cv::Mat());

// Mean squared directional second derivative along (cos p, sin p), p = 0..179 deg.
std::array<double, 180> directionalEnergy(const std::array<double, 6>& means);

// Its minimum over the directions (>= 0): the focus score.
double minDirectionalEnergy(const std::array<double, 6>& means);

}  // namespace traverse::images::internal
