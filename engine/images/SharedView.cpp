#include "images/SharedView.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "images/internal/FocusMoments.hpp"

namespace traverse::images {

struct FocusView::Impl {
  cv::Size frame;                     // the reduced frame (Focus.hpp step 2)
  cv::Rect crop;                      // its focus crop
  internal::Hessian hessian;          // over the crop
  cv::Mat small;                      // CV_32F, reduced by alignScale, for ECC
  int alignScale = 1;
  double score = 0.0;
};

namespace {

// The whole-frame comparison (the fallback).
SharedFocus wholeFrames(const FocusView::Impl& a, const FocusView::Impl& b) {
  SharedFocus out;
  out.logRatio = std::log(std::max(b.score, 1e-12) / std::max(a.score, 1e-12));
  return out;
}

// W at the alignment scale -> W on the reduced frame (pixel centres: x = s x' + (s - 1) / 2).
cv::Mat fullScaleWarp(const cv::Mat& w, int scale) {
  cv::Mat out;
  w.convertTo(out, CV_64F);
  const double s = scale, c = 0.5 * (s - 1.0);
  for (int r = 0; r < 2; ++r) {
    out.at<double>(r, 2) = s * out.at<double>(r, 2) + c -
                           c * (out.at<double>(r, 0) + out.at<double>(r, 1));
  }
  return out;
}

bool plausible(const cv::Mat& w, const cv::Size& frame, double& magnification) {
  const double det = w.at<double>(0, 0) * w.at<double>(1, 1) -
                     w.at<double>(0, 1) * w.at<double>(1, 0);
  magnification = std::sqrt(std::abs(det));
  return det > 0 && magnification > 0.7 && magnification < 1.4 &&
         std::abs(w.at<double>(0, 2)) < 0.5 * frame.width &&
         std::abs(w.at<double>(1, 2)) < 0.5 * frame.height;
}

}  // namespace

Status SharedViewSettings::validate() const {
  if (alignScale < 1 || eccIterations < 1) {
    return Error::invalid("the shared-view align scale and ECC iterations must be >= 1");
  }
  if (eccSmoothing < 1 || eccSmoothing % 2 == 0) {
    return Error::invalid("the shared-view ECC smoothing must be an odd number of pixels");
  }
  if (!(minOverlap > 0 && minOverlap <= 1)) {
    return Error::invalid("the shared-view minimum overlap must be in (0, 1]");
  }
  if (!std::isfinite(magnificationExponent)) {
    return Error::invalid("the shared-view magnification exponent must be finite");
  }
  return Status::success();
}

FocusView::FocusView(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FocusView::FocusView(FocusView&&) noexcept = default;
FocusView& FocusView::operator=(FocusView&&) noexcept = default;
FocusView::~FocusView() = default;

double FocusView::score() const { return impl_->score; }

Result<FocusView> FocusView::make(const GreyImage& grey, const FocusSettings& focus,
                                  const SharedViewSettings& shared) {
  TRAVERSE_TRY(focus.validate());
  TRAVERSE_TRY(shared.validate());
  if (grey.width <= 0 || grey.height <= 0 ||
      grey.pixels.size() != static_cast<std::size_t>(grey.width) * grey.height) {
    return Error::invalid("the focus score needs a non-empty grey image");
  }
  auto impl = std::make_unique<Impl>();
  const cv::Mat m = internal::reducedFrame(grey, focus.maxSide);
  impl->frame = m.size();
  impl->crop = internal::focusCrop(m.size(), focus.crop);
  if (impl->crop.empty()) return Error::invalid("the focus score needs at least 3x3 pixels");
  impl->hessian = internal::hessianOf(m(impl->crop), focus.denoiseSigma);
  impl->score = internal::minDirectionalEnergy(internal::meanProducts(impl->hessian));
  impl->alignScale = shared.alignScale;
  const cv::Size small(std::max(1, m.cols / shared.alignScale),
                       std::max(1, m.rows / shared.alignScale));
  cv::resize(m, impl->small, small, 0, 0, cv::INTER_AREA);
  impl->small.convertTo(impl->small, CV_32F);
  return FocusView(std::move(impl));
}

SharedFocus compareShared(const FocusView& fa, const FocusView& fb,
                          const SharedViewSettings& shared) {
  const auto& a = fa.impl();
  const auto& b = fb.impl();
  if (a.frame != b.frame || a.crop != b.crop || a.alignScale != b.alignScale ||
      a.small.cols < 8 || a.small.rows < 8) {
    return wholeFrames(a, b);
  }
  cv::Mat w = cv::Mat::eye(2, 3, CV_32F);
  try {
    cv::findTransformECC(a.small, b.small, w, cv::MOTION_AFFINE,
                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                          shared.eccIterations, 1e-5),
                         cv::noArray(), shared.eccSmoothing);
  } catch (const cv::Exception&) {
    return wholeFrames(a, b);  // ECC did not converge (or the frames are flat)
  }
  const cv::Mat full = fullScaleWarp(w, a.alignScale);
  SharedFocus out;
  if (!plausible(full, a.frame, out.magnification)) return wholeFrames(a, b);
  cv::Mat cropMask = cv::Mat::zeros(a.frame, CV_8U);
  cropMask(a.crop).setTo(255);
  cv::Mat bInA, aInB;  // dst(x) = src(W x): which of a's pixels land in b's crop
  cv::warpAffine(cropMask, bInA, full, a.frame, cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, 0);
  const cv::Mat sharedA = cropMask & bInA;
  cv::warpAffine(sharedA, aInB, full, a.frame, cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
  const cv::Mat sharedB = cropMask & aInB;
  const double area = static_cast<double>(a.crop.area());
  const double na = cv::countNonZero(sharedA(a.crop)), nb = cv::countNonZero(sharedB(b.crop));
  out.overlap = na / area;
  if (na < shared.minOverlap * area || nb < shared.minOverlap * area) return wholeFrames(a, b);
  using internal::meanProducts;
  const double ea = internal::minDirectionalEnergy(meanProducts(a.hessian, sharedA(a.crop)));
  const double eb = internal::minDirectionalEnergy(meanProducts(b.hessian, sharedB(b.crop)));
  out.aligned = true;
  out.logRatio = std::log(std::max(eb, 1e-12) / std::max(ea, 1e-12)) +
                 shared.magnificationExponent * std::log(out.magnification);
  return out;
}

}  // namespace traverse::images
