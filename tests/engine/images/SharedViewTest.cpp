// Two frames compared on the scene both show (SharedView.hpp), on a real photograph: views
// cut from it with a known shift or zoom and known blur, so what is shared is known.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "TestData.hpp"
#include "images/Focus.hpp"
#include "images/SharedView.hpp"

namespace traverse::images {
namespace {

GreyImage fromMat(const cv::Mat& m) {
  const cv::Mat c = m.clone();
  GreyImage g;
  g.width = c.cols;
  g.height = c.rows;
  g.pixels.assign(c.datastart, c.dataend);
  return g;
}

cv::Mat photo() {
  const cv::Mat p = cv::imread(test::realData("images/stereo_mrpt/0_left.jpg"),
                               cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(p.empty());
  return p;
}

FocusView viewOf(const cv::Mat& m, const FocusSettings& focus = {}) {
  auto v = FocusView::make(fromMat(m), focus);
  EXPECT_TRUE(v.ok()) << v.error().message;
  return std::move(*v);
}

TEST(SharedView, ScoreIsTheFocusScoreAndAFrameMatchesItself) {
  const cv::Mat p = photo();
  const FocusView v = viewOf(p);
  auto s = focusScore(fromMat(p));
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(v.score(), *s);
  const auto same = compareShared(v, v);
  EXPECT_TRUE(same.aligned);
  EXPECT_NEAR(same.magnification, 1.0, 1e-3);
  EXPECT_NEAR(same.logRatio, 0.0, 1e-3);
  EXPECT_GT(same.overlap, 0.99);
}

// The walker's next frame shows the scene 24 px further on, more blurred, and a strip of new,
// busy content (a poster entering the view). Its whole-frame score is the higher one; on the
// shared part of the scene the less blurred frame wins, from either side.
TEST(SharedView, TheLessBlurredFrameWinsOnTheSharedSceneWhenNewContentFoolsTheWholeFrame) {
  const cv::Mat p = photo();
  const int w = p.cols - 48, h = p.rows, shift = 24;
  cv::Mat a, b;
  cv::GaussianBlur(p(cv::Rect(0, 0, w, h)), a, cv::Size(0, 0), 0.8);
  cv::GaussianBlur(p(cv::Rect(shift, 0, w, h)), b, cv::Size(0, 0), 1.4);
  cv::Mat strip(h, shift, CV_8U);
  cv::RNG rng(7);
  rng.fill(strip, cv::RNG::UNIFORM, 0, 256);
  strip.copyTo(b(cv::Rect(w - shift, 0, shift, h)));
  FocusSettings whole;
  whole.crop = 1.0;  // the new strip is inside the scored frame
  const FocusView va = viewOf(a, whole), vb = viewOf(b, whole);
  ASSERT_GT(vb.score(), 1.5 * va.score()) << "the busy strip must fool the whole-frame score";
  const auto ab = compareShared(va, vb), ba = compareShared(vb, va);
  ASSERT_TRUE(ab.aligned);
  ASSERT_TRUE(ba.aligned);
  EXPECT_LT(ab.logRatio, -0.2) << "b is the blurrier frame";
  EXPECT_GT(ba.logRatio, 0.2);
  EXPECT_NEAR(ab.overlap, 1.0 - static_cast<double>(shift) / w, 0.01);
  EXPECT_NEAR(ab.magnification, 1.0, 0.01);
  // The same frames without the busy strip: both comparisons agree with the scores.
  cv::GaussianBlur(p(cv::Rect(shift, 0, w, h)), b, cv::Size(0, 0), 1.4);
  const FocusView plain = viewOf(b, whole);
  EXPECT_LT(plain.score(), va.score());
  EXPECT_LT(compareShared(va, plain).logRatio, -0.2);
}

TEST(SharedView, AZoomIsMeasuredAsMagnification) {
  const cv::Mat p = photo();
  const double zoom = 1.05;
  cv::Mat big;
  cv::resize(p, big, cv::Size(), zoom, zoom, cv::INTER_CUBIC);
  const cv::Rect centre((big.cols - p.cols) / 2, (big.rows - p.rows) / 2, p.cols, p.rows);
  const auto r = compareShared(viewOf(p), viewOf(big(centre)));
  ASSERT_TRUE(r.aligned);
  EXPECT_NEAR(r.magnification, zoom, 0.01);
  // a's crop appears 1.05 times larger in b, so only 1 / 1.05 of it per side is in b's crop.
  EXPECT_NEAR(r.overlap, 1.0 / (zoom * zoom), 0.01);
}

TEST(SharedView, UnrelatedOrMismatchedFramesFallBackToWholeFrameScores) {
  const cv::Mat p = photo();
  const cv::Mat other = cv::imread(test::realData("images/focus_stack_pcb/pcb_001.jpg"),
                                   cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(other.empty());
  cv::Mat small;
  cv::resize(p, small, cv::Size(p.cols / 2, p.rows / 2), 0, 0, cv::INTER_AREA);
  const FocusView a = viewOf(p), b = viewOf(small);
  const auto r = compareShared(a, b);  // different sizes
  EXPECT_FALSE(r.aligned);
  EXPECT_NEAR(r.logRatio, std::log(b.score() / a.score()), 1e-12);

  cv::Mat flat(p.size(), CV_8U, cv::Scalar(128));
  const auto f = compareShared(a, viewOf(flat));  // nothing to align on
  EXPECT_FALSE(f.aligned);

  SharedViewSettings bad;
  bad.eccSmoothing = 4;
  EXPECT_FALSE(FocusView::make(fromMat(p), {}, bad).ok());
  bad = {};
  bad.minOverlap = 0.0;
  EXPECT_FALSE(bad.validate().ok());
  EXPECT_FALSE(FocusView::make(GreyImage{2, 2, std::vector<std::uint8_t>(4, 9)}).ok());
  EXPECT_FALSE(FocusView::make(GreyImage{4, 4, {}}).ok());
}

}  // namespace
}  // namespace traverse::images
