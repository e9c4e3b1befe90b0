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

// Steps 4-5 up to the averaging: the cropped frame smoothed by `denoiseSigma` and its Hessian
// entries a = Ixx, b = Ixy, d = Iyy (CV_32F, the crop's size).
struct Hessian {
  cv::Mat a, b, d;
};
Hessian hessianOf(const cv::Mat& cropped, double denoiseSigma);

// The six products aa bb dd ab ad bd averaged over `mask` (8-bit, same size; empty =
// everywhere), in one pass without product images (a frame's six 1 MB products, allocated
// and freed per frame, cost more in page faults than the arithmetic).
std::array<double, 6> meanProducts(const Hessian& h, const cv::Mat& mask = cv::Mat());

// Mean squared directional second derivative along (cos p, sin p), p = 0..179 deg.
std::array<double, 180> directionalEnergy(const std::array<double, 6>& means);

// Its minimum over the directions (>= 0): the focus score.
double minDirectionalEnergy(const std::array<double, 6>& means);

}  // namespace traverse::images::internal
