#include "images/Focus.hpp"

#include "images/internal/FocusMoments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace traverse::images {
namespace {

struct Layout {
  int type = 0;      // CV_8UC1, CV_16UC1, CV_8UC3, CV_8UC4
  int toBgr = -1;    // cvtColor code to BGR, -1 when already BGR or grey
};

Result<Layout> layoutOf(const std::string& encoding, const std::string& name) {
  if (encoding == "mono8" || encoding == "8UC1") return Layout{CV_8UC1, -1};
  if (encoding == "mono16" || encoding == "16UC1") return Layout{CV_16UC1, -1};
  if (encoding == "bgr8" || encoding == "8UC3") return Layout{CV_8UC3, -1};
  if (encoding == "rgb8") return Layout{CV_8UC3, cv::COLOR_RGB2BGR};
  if (encoding == "bgra8" || encoding == "8UC4") return Layout{CV_8UC4, cv::COLOR_BGRA2BGR};
  if (encoding == "rgba8") return Layout{CV_8UC4, cv::COLOR_RGBA2BGR};
  return Error::unsupported(name + ": image encoding '" + encoding + "' is not supported");
}

// The message's pixels as an 8-bit grey or BGR Mat (a copy; the message may go away).
Result<cv::Mat> imageToMat(const msg::Image& image, const std::string& name) {
  auto layout = layoutOf(image.encoding, name);
  if (!layout) return layout.error();
  if (image.width == 0 || image.height == 0 || image.width > 65535 || image.height > 65535) {
    return Error::format(name + ": image of " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " pixels");
  }
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) *
                               CV_ELEM_SIZE(layout->type);
  const std::size_t step = image.step == 0 ? rowBytes : image.step;
  if (step < rowBytes || image.data.size() < step * (image.height - 1) + rowBytes) {
    return Error::format(name + ": image data holds " + std::to_string(image.data.size()) +
                         " bytes, fewer than its " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " " + image.encoding + " pixels need");
  }
  const cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width),
                     layout->type, const_cast<std::uint8_t*>(image.data.data()), step);
  cv::Mat m = view.clone();
  if (image.isBigendian && layout->type == CV_16UC1) {
    for (int r = 0; r < m.rows; ++r) {
      auto* p = m.ptr<std::uint16_t>(r);
      for (int c = 0; c < m.cols; ++c) p[c] = static_cast<std::uint16_t>((p[c] << 8) | (p[c] >> 8));
    }
  }
  if (layout->type == CV_16UC1) m.convertTo(m, CV_8UC1, 1.0 / 256.0);
  if (layout->toBgr >= 0) cv::cvtColor(m, m, layout->toBgr);
  return m;
}

GreyImage toGreyImage(const cv::Mat& m) {
  cv::Mat grey;
  if (m.channels() == 1) {
    grey = m;
  } else {
    cv::cvtColor(m, grey, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 256.0);
  GreyImage out;
  out.width = grey.cols;
  out.height = grey.rows;
  out.pixels.resize(static_cast<std::size_t>(grey.cols) * grey.rows);
  for (int r = 0; r < grey.rows; ++r) {
    std::copy_n(grey.ptr<std::uint8_t>(r), grey.cols,
                out.pixels.data() + static_cast<std::size_t>(r) * grey.cols);
  }
  return out;
}

}  // namespace

Status FocusSettings::validate() const {
  if (!(crop > 0.0 && crop <= 1.0)) return Error::invalid("the focus crop must be in (0, 1]");
  if (maxSide < 0) return Error::invalid("the focus maxSide must be >= 0 pixels");
  if (!(denoiseSigma >= 0 && denoiseSigma <= 10)) {
    return Error::invalid("the focus denoise sigma must be 0..10 pixels");
  }
  return Status::success();
}

Result<double> focusScore(const GreyImage& grey, const FocusSettings& settings) {
  TRAVERSE_TRY(settings.validate());
  if (grey.width <= 0 || grey.height <= 0 ||
      grey.pixels.size() != static_cast<std::size_t>(grey.width) * grey.height) {
    return Error::invalid("the focus score needs a non-empty grey image");
  }
  const cv::Mat m = internal::reducedFrame(grey, settings.maxSide);
  const cv::Rect crop = internal::focusCrop(m.size(), settings.crop);
  if (crop.empty()) return Error::invalid("the focus score needs at least 3x3 pixels");
  return internal::minDirectionalEnergy(
      internal::meanProducts(internal::hessianOf(m(crop), settings.denoiseSigma)));
}

Result<GreyImage> decodeGrey(const std::uint8_t* data, std::size_t size,
                             const std::string& name) {
  if (data == nullptr || size == 0) return Error::format(name + ": the image holds no bytes");
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return Error::format(name + ": the image is larger than 2 GB");
  }
  const cv::Mat bytes(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) {
    return Error::format(name + ": the " + std::to_string(size) +
                         " image bytes cannot be decoded (corrupt or not JPEG/PNG)");
  }
  return toGreyImage(decoded);
}

Result<GreyImage> imageToGrey(const msg::Image& image, const std::string& name) {
  auto m = imageToMat(image, name);
  if (!m) return m.error();
  return toGreyImage(*m);
}

Result<double> focusScore(const msg::CompressedImage& image, const std::string& name,
                          const FocusSettings& settings) {
  auto grey = decodeGrey(image.data.data(), image.data.size(), name);
  if (!grey) return grey.error();
  return focusScore(*grey, settings);
}

Result<double> focusScore(const msg::Image& image, const std::string& name,
                          const FocusSettings& settings) {
  auto grey = imageToGrey(image, name);
  if (!grey) return grey.error();
  return focusScore(*grey, settings);
}

Result<std::vector<std::uint8_t>> encodeJpeg(const msg::Image& image, const std::string& name,
                                             int quality) {
  if (quality < 1 || quality > 100) return Error::invalid("JPEG quality must be 1..100");
  auto m = imageToMat(image, name);
  if (!m) return m.error();
  std::vector<std::uint8_t> out;
  if (!cv::imencode(".jpg", *m, out, {cv::IMWRITE_JPEG_QUALITY, quality})) {
    return Error::format(name + ": the image cannot be encoded as JPEG");
  }
  return out;
}

}  // namespace traverse::images

namespace traverse::images::internal {

cv::Mat reducedFrame(const GreyImage& grey, int maxSide) {
  const cv::Mat m(grey.height, grey.width, CV_8UC1, const_cast<std::uint8_t*>(grey.pixels.data()));
  const int side = std::max(grey.width, grey.height);
  if (maxSide <= 0 || side <= maxSide) return m;
  const int factor = (side + maxSide - 1) / maxSide;
  cv::Mat small;
  cv::resize(m, small, cv::Size(std::max(1, m.cols / factor), std::max(1, m.rows / factor)), 0, 0,
             cv::INTER_AREA);
  return small;
}

cv::Rect focusCrop(const cv::Size& size, double crop) {
  const int w = static_cast<int>(std::lround(size.width * crop));
  const int h = static_cast<int>(std::lround(size.height * crop));
  if (w < 3 || h < 3) return {};
  return {(size.width - w) / 2, (size.height - h) / 2, w, h};
}

Hessian hessianOf(const cv::Mat& cropped, double denoiseSigma) {
  cv::Mat smooth;
  cropped.convertTo(smooth, CV_32F);
  if (denoiseSigma > 0) {
    cv::GaussianBlur(smooth, smooth, cv::Size(0, 0), denoiseSigma, 0, cv::BORDER_REPLICATE);
  }
  static const cv::Mat kxx = (cv::Mat_<float>(1, 3) << 1, -2, 1);
  static const cv::Mat kyy = (cv::Mat_<float>(3, 1) << 1, -2, 1);
  static const cv::Mat kxy =
      (cv::Mat_<float>(3, 3) << 0.25f, 0, -0.25f, 0, 0, 0, -0.25f, 0, 0.25f);
  Hessian h;
  cv::filter2D(smooth, h.a, CV_32F, kxx, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(smooth, h.b, CV_32F, kxy, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  cv::filter2D(smooth, h.d, CV_32F, kyy, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return h;
}

std::array<double, 6> meanProducts(const Hessian& h, const cv::Mat& mask) {
  std::array<double, 6> sum{};
  std::size_t n = 0;
  for (int r = 0; r < h.a.rows; ++r) {
    const float* a = h.a.ptr<float>(r);
    const float* b = h.b.ptr<float>(r);
    const float* d = h.d.ptr<float>(r);
    const std::uint8_t* m = mask.empty() ? nullptr : mask.ptr<std::uint8_t>(r);
    double aa = 0, bb = 0, dd = 0, ab = 0, ad = 0, bd = 0;
    int count = 0;
    for (int c = 0; c < h.a.cols; ++c) {
      if (m != nullptr && m[c] == 0) continue;
      const double x = a[c], y = b[c], z = d[c];
      aa += x * x;
      bb += y * y;
      dd += z * z;
      ab += x * y;
      ad += x * z;
      bd += y * z;
      ++count;
    }
    sum[0] += aa;
    sum[1] += bb;
    sum[2] += dd;
    sum[3] += ab;
    sum[4] += ad;
    sum[5] += bd;
    n += static_cast<std::size_t>(count);
  }
  if (n > 0) {
    for (double& v : sum) v /= static_cast<double>(n);
  }
  return sum;
}

// With the Hessian entries a = Ixx, b = Ixy, d = Iyy (central differences), the second
// derivative along u = (cos p, sin p) is c^2 a + 2 c s b + s^2 d, so its mean square is a
// quartic form in (c, s) of the six moments <aa> <bb> <dd> <ab> <ad> <bd>, evaluated every
// degree (a motion blur at 20 deg is seen at 20 deg, not at the nearest of a few kernels).
std::array<double, 180> directionalEnergy(const std::array<double, 6>& m) {
  const double aa = m[0], bb = m[1], dd = m[2], ab = m[3], ad = m[4], bd = m[5];
  std::array<double, 180> e{};
  for (int deg = 0; deg < 180; ++deg) {
    const double p = deg * CV_PI / 180.0, c = std::cos(p), s = std::sin(p);
    const double c2 = c * c, s2 = s * s;
    e[deg] = c2 * c2 * aa + s2 * s2 * dd + c2 * s2 * (4 * bb + 2 * ad) +
             4 * c * s * (c2 * ab + s2 * bd);
  }
  return e;
}

double minDirectionalEnergy(const std::array<double, 6>& means) {
  const auto e = directionalEnergy(means);
  return std::max(*std::min_element(e.begin(), e.end()), 0.0);
}

}  // namespace traverse::images::internal
