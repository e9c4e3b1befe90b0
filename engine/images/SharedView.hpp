#pragma once
// Two frames of one camera compared on the part of the scene both show.
//
// The candidates of one keyframe span are taken ~0.2 s apart while the operator walks
// ~0.3 m: what enters and leaves the view, and the scale of what stays, change their
// whole-frame focus scores (Focus.hpp) as much as a small difference in motion blur does.
// compareShared() scores both frames on the same scene content instead:
//   1. both reduced frames (Focus.hpp step 2) are reduced again by `alignScale` (area
//      averaging) and aligned by an affine warp W (OpenCV ECC, `eccSmoothing` px Gaussian
//      pre-filter, `eccIterations`), b's pixel = W * a's pixel;
//   2. the shared region: the pixels of a's focus crop (step 3) whose image under W falls in
//      b's crop, and their image in b;
//   3. each frame's focus score (steps 4-5) averaged over its part of the shared region only;
//   4. logRatio = ln(score_b / score_a) + magnificationExponent * ln(m), with m = sqrt|det W|
//      the magnification from a to b. The term corrects the density of detail, which falls as
//      content grows in the image (as 1/m for step edges between textured surfaces, not at all
//      for detail finer than a pixel); 0.5 sits between the two.
// When ECC does not converge, W is implausible (m outside 0.7..1.4, a shift beyond half the
// frame) or the shared region is below `minOverlap` of the crop, the whole-frame scores are
// compared instead (aligned = false). Deterministic; thread-safe (const objects).
#include <memory>

#include "core/Result.hpp"
#include "images/Focus.hpp"

namespace traverse::images {

struct SharedViewSettings {
  int alignScale = 4;                  // >= 1
  int eccIterations = 60;              // >= 1
  int eccSmoothing = 5;                // [px] odd, at the alignment scale
  double magnificationExponent = 0.5;  // see step 4
  double minOverlap = 0.2;             // (0, 1] fraction of the focus crop
  Status validate() const;
};

// A frame prepared for comparisons: its focus products and its small copy for alignment.
class FocusView {
 public:
  // Error::invalid as focusScore() for frames that are too small.
  static Result<FocusView> make(const GreyImage& grey, const FocusSettings& focus = {},
                                const SharedViewSettings& shared = {});
  double score() const;  // == focusScore(grey, focus)
  FocusView(FocusView&&) noexcept;
  FocusView& operator=(FocusView&&) noexcept;
  ~FocusView();

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit FocusView(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct SharedFocus {
  double logRatio = 0.0;       // > 0: b is the sharper frame of the two
  bool aligned = false;        // false: whole-frame scores compared
  double overlap = 0.0;        // shared fraction of a's crop
  double magnification = 1.0;  // m of step 4
};

// Views made with the same settings (the `shared` passed here must be the one they used).
SharedFocus compareShared(const FocusView& a, const FocusView& b,
                          const SharedViewSettings& shared = {});

}  // namespace traverse::images
