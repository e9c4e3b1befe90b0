// The focus score on the real photographs (progressively blurred copies must rank in
// order; the focus stack's all-in-focus composite beats its slices), raw Image encodings,
// camera names from topics, and bad input (corrupt JPEG, short raw data).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "TestData.hpp"
#include "images/Focus.hpp"
#include "images/ImageSelection.hpp"

namespace traverse::images {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

GreyImage fromMat(const cv::Mat& grey) {
  GreyImage g;
  g.width = grey.cols;
  g.height = grey.rows;
  g.pixels.assign(grey.datastart, grey.dataend);
  return g;
}

cv::Mat toMat(const GreyImage& g) {
  return cv::Mat(g.height, g.width, CV_8UC1, const_cast<std::uint8_t*>(g.pixels.data()));
}

std::vector<std::string> realPhotos() {
  std::vector<std::string> out;
  for (const char* dir : {"images/stereo_mrpt", "images/focus_stack_pcb"}) {
    for (const auto& e : fs::directory_iterator(test::realData(dir))) {
      if (e.path().extension() == ".jpg") out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

double scoreOf(const cv::Mat& grey) {
  auto s = focusScore(fromMat(grey));
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s ? *s : 0.0;
}

TEST(Focus, BlurredCopiesOfEveryRealPhotoRankInOrder) {
  const auto photos = realPhotos();
  ASSERT_GE(photos.size(), 12u) << "stereo_mrpt and focus_stack_pcb hold 8 + 4 JPEGs";
  const double sigmas[] = {0.5, 1.0, 2.0, 4.0, 8.0};
  for (const auto& path : photos) {
    const auto bytes = readBytes(path);
    auto grey = decodeGrey(bytes.data(), bytes.size(), path);
    ASSERT_TRUE(grey.ok()) << grey.error().message;
    const cv::Mat original = toMat(*grey).clone();
    std::vector<double> scores = {scoreOf(original)};
    std::string line = fs::path(path).filename().string() + " " +
                       std::to_string(original.cols) + "x" + std::to_string(original.rows) +
                       ": " + std::to_string(scores[0]);
    for (double sigma : sigmas) {
      cv::Mat blurred;
      cv::GaussianBlur(original, blurred, cv::Size(0, 0), sigma);
      scores.push_back(scoreOf(blurred));
      line += " > " + std::to_string(scores.back());
    }
    std::cout << line << "\n";
    for (std::size_t i = 1; i < scores.size(); ++i) {
      EXPECT_LT(scores[i], scores[i - 1]) << path << ": sigma " << sigmas[i - 1]
                                          << " does not score below the previous copy";
    }
  }
}

TEST(Focus, BlurredCopiesRankInOrderAfterJpegRoundTrip) {
  // As a camera would store them: each copy re-encoded to JPEG, scored from the bytes.
  for (const auto& path : realPhotos()) {
    const cv::Mat colour = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(colour.empty()) << path;
    double previous = INFINITY;
    for (double sigma : {0.0, 1.0, 2.0, 4.0, 8.0}) {
      cv::Mat blurred = colour;
      if (sigma > 0) cv::GaussianBlur(colour, blurred, cv::Size(0, 0), sigma);
      msg::CompressedImage image;
      image.format = "jpeg";
      ASSERT_TRUE(cv::imencode(".jpg", blurred, image.data, {cv::IMWRITE_JPEG_QUALITY, 90}));
      auto s = focusScore(image, path);
      ASSERT_TRUE(s.ok()) << s.error().message;
      EXPECT_LT(*s, previous) << path << " sigma " << sigma;
      previous = *s;
    }
  }
}

TEST(Focus, AllInFocusCompositeBeatsEachSliceOfTheFocusStack) {
  auto score = [](const std::string& name) {
    const auto bytes = readBytes(test::realData("images/focus_stack_pcb/" + name));
    auto s = focusScore(msg::CompressedImage{{}, "jpeg", bytes}, name);
    EXPECT_TRUE(s.ok()) << (s ? "" : s.error().message);
    return s ? *s : 0.0;
  };
  const double all = score("expected_allinfocus.jpg");
  for (const char* slice : {"pcb_001.jpg", "pcb_004.jpg", "pcb_007.jpg"}) {
    const double s = score(slice);
    std::cout << slice << " " << s << " < all-in-focus " << all << "\n";
    EXPECT_GT(all, s) << slice;
  }
}

TEST(Focus, RawEncodingsScoreLikeTheirGreyImage) {
  const cv::Mat colour = cv::imread(test::realData("images/stereo_mrpt/0_left.jpg"));
  ASSERT_FALSE(colour.empty());
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  const double expected = scoreOf(grey);
  auto raw = [&](const cv::Mat& m, const std::string& encoding) {
    msg::Image image;
    image.width = static_cast<std::uint32_t>(m.cols);
    image.height = static_cast<std::uint32_t>(m.rows);
    image.encoding = encoding;
    image.step = static_cast<std::uint32_t>(m.cols * m.elemSize());
    for (int r = 0; r < m.rows; ++r) {
      image.data.insert(image.data.end(), m.ptr<std::uint8_t>(r),
                        m.ptr<std::uint8_t>(r) + image.step);
    }
    return image;
  };
  cv::Mat rgb, wide;
  cv::cvtColor(colour, rgb, cv::COLOR_BGR2RGB);
  grey.convertTo(wide, CV_16UC1, 256.0);
  for (const auto& image : {raw(colour, "bgr8"), raw(rgb, "rgb8"), raw(grey, "mono8"),
                            raw(wide, "mono16")}) {
    auto s = focusScore(image, image.encoding);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_NEAR(*s, expected, 0.01 * expected) << image.encoding;
    auto jpeg = encodeJpeg(image, image.encoding);
    ASSERT_TRUE(jpeg.ok());
    const cv::Mat back = cv::imdecode(*jpeg, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(back.cols, colour.cols);
    EXPECT_EQ(back.rows, colour.rows);
  }
  auto yuv = raw(colour, "yuv422");
  auto s = focusScore(yuv, "/cam/image_raw frame");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::Unsupported);
  EXPECT_NE(s.error().message.find("yuv422"), std::string::npos);
}

TEST(Focus, BadInputGivesOneSentenceErrors) {
  const auto name = std::string("/camera/front/image_raw/compressed frame at 12.300 s");
  std::vector<std::uint8_t> garbage(5000);
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<std::uint8_t>(i * 37);
  auto a = focusScore(msg::CompressedImage{{}, "jpeg", garbage}, name);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.error().kind, ErrorKind::Format);
  EXPECT_EQ(a.error().message.rfind(name, 0), 0u) << a.error().message;
  auto empty = focusScore(msg::CompressedImage{{}, "jpeg", {}}, name);
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().kind, ErrorKind::Format);

  // A JPEG cut in half decodes (libjpeg fills the blocks it lacks flat, without detail), so
  // it has a score, lower than the whole frame's: measured 43.6 against 71.7 (0.61 of it);
  // the bounds, 0.4-0.8 of it, leave room for a change of the score's arithmetic.
  auto jpeg = readBytes(test::realData("images/stereo_mrpt/1_left.jpg"));
  auto whole = focusScore(msg::CompressedImage{{}, "jpeg", jpeg}, name);
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  auto cut = jpeg;
  cut.resize(cut.size() / 2);
  auto b = focusScore(msg::CompressedImage{{}, "jpeg", cut}, name);
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_TRUE(std::isfinite(*b));
  EXPECT_GT(*b, 0.4 * *whole);
  EXPECT_LT(*b, 0.8 * *whole);
  // With its header trashed: an error in one sentence.
  auto trashed = jpeg;
  for (std::size_t i = 2; i < 600; ++i) trashed[i] = 0xff;
  auto c = focusScore(msg::CompressedImage{{}, "jpeg", trashed}, name);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, ErrorKind::Format);

  msg::Image shortRaw;
  shortRaw.width = 640;
  shortRaw.height = 480;
  shortRaw.encoding = "mono8";
  shortRaw.step = 640;
  shortRaw.data.resize(640 * 100);
  auto d = focusScore(shortRaw, "/cam/image_raw frame at 1.000 s");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().kind, ErrorKind::Format);
  EXPECT_NE(d.error().message.find("fewer than"), std::string::npos) << d.error().message;
  FocusSettings bad;
  bad.crop = 0.0;
  EXPECT_FALSE(focusScore(GreyImage{4, 4, std::vector<std::uint8_t>(16, 1)}, bad).ok());
  EXPECT_FALSE(focusScore(GreyImage{2, 2, std::vector<std::uint8_t>(4, 1)}).ok());
}

TEST(Focus, CameraNamesComeFromTopics) {
  EXPECT_EQ(cameraName("/camera/front/image_raw/compressed"), "front");
  EXPECT_EQ(cameraName("/camera/back/image_raw/compressed"), "back");
  EXPECT_EQ(cameraName("/usb_cam/image_raw"), "usb_cam");
  EXPECT_EQ(cameraName("/stereo/left/image_rect_color/compressed"), "left");
  EXPECT_EQ(cameraName("/camera/image_raw"), "camera");
  EXPECT_EQ(cameraName("/image_raw"), "image_raw");
  EXPECT_EQ(cameraName("webcam"), "webcam");
}

}  // namespace
}  // namespace traverse::images
