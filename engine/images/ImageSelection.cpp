#include "images/ImageSelection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "io/messages/RosSerialization.hpp"

namespace traverse::images {
namespace {

constexpr const char* kCompressed = "sensor_msgs/CompressedImage";
constexpr const char* kRaw = "sensor_msgs/Image";

bool isStreamSuffix(const std::string& part) {
  static const std::set<std::string> suffixes = {
      "compressed", "compressedDepth", "theora", "raw", "image", "image_raw", "image_rect",
      "image_color", "image_rect_color", "image_mono", "image_rect_mono", "image_rect_raw"};
  return suffixes.count(part) > 0;
}

std::string fileSafe(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return out.empty() ? "camera" : out;
}

std::string stampText(double stamp) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", stamp);
  return buf;
}

constexpr const char* kImu = "sensor_msgs/Imu";

// One candidate frame of a (span, camera), held until the span is decided.
struct Candidate {
  double stamp = 0.0, score = 0.0;
  double gyro = std::numeric_limits<double>::quiet_NaN();  // [rad/s] mean |w|, NaN: no IMU
  std::vector<std::uint8_t> bytes;  // encoded, as it will be written
  std::string extension;
  // The frame prepared for the shared-view comparison (sharedView on), made once while the
  // frame is decoded for its score and shared by every span it is a candidate of.
  std::shared_ptr<const FocusView> view;
};

struct Slot {  // one (span, camera)
  std::vector<Candidate> inSpan, near;
};

bool startsWith(const std::vector<std::uint8_t>& b, std::initializer_list<std::uint8_t> magic) {
  return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
}

// The focus score of a grey frame, and with sharedView its FocusView (whose score is the
// same number), so that no frame is decoded or filtered twice.
Status scoreGrey(const GreyImage& grey, const std::string& name, const SelectionSettings& s,
                 Candidate& f) {
  if (!s.sharedView) {
    auto score = focusScore(grey, s.focus);
    if (!score) return Error::invalid(name + ": " + score.error().message);
    f.score = *score;
    return {};
  }
  auto view = FocusView::make(grey, s.focus, s.shared);
  if (!view) return Error::invalid(name + ": " + view.error().message);
  f.score = view->score();
  f.view = std::make_shared<const FocusView>(std::move(*view));
  return {};
}

// Decodes and scores one message; the bytes it would be written as come with it.
Result<Candidate> scoreMessage(const BagMessageView& m, const CameraTopic& cam, double stamp,
                               const SelectionSettings& s) {
  const std::string name = cam.topic + " frame at " + stampText(stamp) + " s";
  Candidate f;
  f.stamp = stamp;
  if (cam.type == kCompressed) {
    auto image = ros::decode<msg::CompressedImage>(m.data, m.size);
    if (!image) return Error::format(name + ": " + image.error().message);
    auto grey = decodeGrey(image->data.data(), image->data.size(), name);
    if (!grey) return grey.error();
    TRAVERSE_TRY(scoreGrey(*grey, name, s, f));
    f.bytes = std::move(image->data);
    f.extension = startsWith(f.bytes, {0x89, 'P', 'N', 'G'}) ? ".png" : ".jpg";
    return f;
  }
  auto image = ros::decode<msg::Image>(m.data, m.size);
  if (!image) return Error::format(name + ": " + image.error().message);
  auto grey = imageToGrey(*image, name);
  if (!grey) return grey.error();
  TRAVERSE_TRY(scoreGrey(*grey, name, s, f));
  auto jpeg = encodeJpeg(*image, name, s.jpegQuality);
  if (!jpeg) return jpeg.error();
  f.bytes = std::move(*jpeg);
  f.extension = ".jpg";
  return f;
}

// (header stamp, |angular velocity|) of the bag's first Imu topic, in stamp order.
Result<std::vector<std::pair<double, double>>> gyroRates(const BagReader& bag,
                                                         const Progress& progress) {
  std::vector<std::pair<double, double>> out;
  BagQuery query;
  for (const auto& t : bag.info().topics) {
    if (t.type == kImu) {
      query.topics.insert(t.topic);
      break;
    }
  }
  if (query.topics.empty()) return out;
  auto st = bag.read(query, [&](const BagMessageView& m) -> Status {
    if (progress.cancelled()) return Error::cancelled();
    auto imu = ros::decode<msg::Imu>(m.data, m.size);
    if (!imu) return Status::success();  // a damaged IMU message only loses its tie-break
    const auto& w = imu->angularVelocity;
    const double rate = std::sqrt(w.x * w.x + w.y * w.y + w.z * w.z);
    if (std::isfinite(rate)) out.emplace_back(imu->header.stamp.toSec(), rate);
    return Status::success();
  });
  if (!st) return st.error();
  std::sort(out.begin(), out.end());
  return out;
}

double meanRate(const std::vector<std::pair<double, double>>& rates, double stamp, double half) {
  auto it = std::lower_bound(rates.begin(), rates.end(), std::make_pair(stamp - half, -1.0));
  double sum = 0.0;
  int n = 0;
  for (; it != rates.end() && it->first <= stamp + half; ++it, ++n) sum += it->second;
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

// The index of the chosen candidate (see the header: pairwise, in time order).
std::size_t decide(const std::vector<Candidate>& c, const SelectionSettings& s) {
  if (c.size() < 2) return 0;
  std::size_t best = 0;
  for (std::size_t k = 1; k < c.size(); ++k) {
    double d = std::log(std::max(c[k].score, 1e-12) / std::max(c[best].score, 1e-12));
    if (c[best].view && c[k].view) {
      d = compareShared(*c[best].view, *c[k].view, s.shared).logRatio;
    }
    const double dg = c[k].gyro - c[best].gyro;
    if (std::isfinite(dg)) d -= s.gyroWeight * dg;
    if (d > 0) best = k;
  }
  return best;
}

Status writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) return Error::io(path + ": cannot be written");
  return Status::success();
}

std::string fileName(std::uint32_t id, const std::string& camera, const std::string& ext) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "kf%04u_", id);
  return std::string("images/") + buf + fileSafe(camera) + ext;
}

}  // namespace

std::string cameraName(const std::string& topic) {
  std::vector<std::string> parts;
  std::stringstream in(topic);
  for (std::string p; std::getline(in, p, '/');) {
    if (!p.empty()) parts.push_back(p);
  }
  while (parts.size() > 1 && isStreamSuffix(parts.back())) parts.pop_back();
  return parts.empty() ? "camera" : parts.back();
}

std::vector<CameraTopic> cameraTopics(const BagReader& bag) {
  std::vector<CameraTopic> out;
  for (const auto& t : bag.info().topics) {
    if (t.type == kCompressed || t.type == kRaw) out.push_back({t.topic, t.type, ""});
  }
  std::map<std::string, int> seen;
  for (auto& c : out) {
    const std::string base = cameraName(c.topic);
    const int n = ++seen[base];
    c.camera = n == 1 ? base : base + "_" + std::to_string(n);
  }
  return out;
}

Status SelectionSettings::validate() const {
  if (!(nearWindow >= 0.0)) return Error::invalid("the image near window must be >= 0 s");
  if (!(gyroWeight >= 0.0) || !(gyroWindow > 0.0)) {
    return Error::invalid("the image gyro weight must be >= 0 and its window > 0 s");
  }
  TRAVERSE_TRY(shared.validate());
  if (jpegQuality < 1 || jpegQuality > 100) {
    return Error::invalid("the image JPEG quality must be 1..100");
  }
  return focus.validate();
}

Result<std::vector<std::vector<ImageChoice>>> chooseImages(
    const BagReader& bag, const std::vector<KeyframeSpan>& spans, const std::string& outDir,
    const SelectionSettings& settings, const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  for (const auto& s : spans) {
    if (!(s.from <= s.to)) return Error::invalid("a keyframe span ends before it starts");
  }
  std::vector<CameraTopic> cams;
  for (auto& c : cameraTopics(bag)) {
    const auto& want = settings.topics;
    if (want.empty() || std::find(want.begin(), want.end(), c.topic) != want.end()) {
      cams.push_back(c);
    }
  }
  std::vector<std::vector<ImageChoice>> out(spans.size());
  if (cams.empty() || spans.empty()) return out;
  if (!outDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(outDir + "/images", ec);
    if (ec) return Error::io(outDir + "/images: cannot be created (" + ec.message() + ")");
  }
  std::vector<std::pair<double, double>> rates;
  if (settings.gyroWeight > 0) {
    auto r = gyroRates(bag, progress);
    if (!r) return r.error();
    rates = std::move(*r);
  }

  BagQuery query;
  std::map<std::string, std::size_t> camOf;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    query.topics.insert(cams[c].topic);
    camOf[cams[c].topic] = c;
  }
  const double total = std::max<double>(1.0, static_cast<double>(bag.count(query)));
  const double w = settings.nearWindow;
  std::vector<std::vector<Slot>> slots(spans.size(), std::vector<Slot>(cams.size()));
  std::vector<bool> decided(spans.size(), false);
  std::vector<std::size_t> byEnd(spans.size());
  for (std::size_t k = 0; k < spans.size(); ++k) byEnd[k] = k;
  std::sort(byEnd.begin(), byEnd.end(),
            [&](std::size_t a, std::size_t b) { return spans[a].to < spans[b].to; });
  std::size_t nextToDecide = 0;

  auto finish = [&](std::size_t k) -> Status {
    decided[k] = true;
    for (std::size_t c = 0; c < cams.size(); ++c) {
      auto& slot = slots[k][c];
      std::vector<Candidate>& set = slot.inSpan.empty() ? slot.near : slot.inSpan;
      if (set.empty()) continue;
      std::sort(set.begin(), set.end(),
                [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
      const std::size_t pick = decide(set, settings);
      ImageChoice choice;
      choice.camera = cams[c].camera;
      choice.topic = cams[c].topic;
      choice.stamp = set[pick].stamp;
      choice.score = set[pick].score;
      for (const auto& f : set) choice.candidates.push_back({f.stamp, f.score});
      if (!outDir.empty()) {
        choice.file = fileName(spans[k].id, choice.camera, set[pick].extension);
        TRAVERSE_TRY(writeBytes(outDir + "/" + choice.file, set[pick].bytes));
      }
      out[k].push_back(std::move(choice));
    }
    slots[k] = std::vector<Slot>(cams.size());
    return Status::success();
  };

  std::size_t seen = 0;
  auto st = bag.read(query, [&](const BagMessageView& m) -> Status {
    if (progress.cancelled()) return Error::cancelled();
    progress.report(static_cast<double>(++seen) / total, "choosing images");
    const std::size_t c = camOf.at(m.connection->topic);
    auto header = ros::decodeHeader(m.data, m.size);
    if (!header) {
      progress.warn(cams[c].topic + ": a frame without a readable header is skipped");
      return Status::success();
    }
    const double stamp = header->stamp.toSec();
    // Spans the stream has passed (by more than the near window and 1 s) are decided now.
    while (nextToDecide < byEnd.size() &&
           spans[byEnd[nextToDecide]].to + w + 1.0 < stamp) {
      TRAVERSE_TRY(finish(byEnd[nextToDecide++]));
    }
    std::vector<std::size_t> relevant;
    for (std::size_t k = 0; k < spans.size(); ++k) {
      if (decided[k]) continue;
      const bool inside = stamp >= spans[k].from && stamp <= spans[k].to;
      const bool near = stamp >= spans[k].from - w && stamp <= spans[k].to + w;
      if (inside || (near && slots[k][c].inSpan.empty())) relevant.push_back(k);
    }
    if (relevant.empty()) return Status::success();
    auto frame = scoreMessage(m, cams[c], stamp, settings);
    if (!frame) {
      progress.warn(frame.error().message + "; the frame is skipped");
      return Status::success();
    }
    frame->gyro = meanRate(rates, stamp, settings.gyroWindow);
    for (std::size_t k : relevant) {
      auto& slot = slots[k][c];
      if (stamp >= spans[k].from && stamp <= spans[k].to) {
        slot.near.clear();  // a frame inside the span: the near ones are not candidates
        slot.inSpan.push_back(*frame);
      } else {
        slot.near.push_back(*frame);
      }
    }
    return Status::success();
  });
  if (!st) return st.error();
  for (; nextToDecide < byEnd.size(); ++nextToDecide) {
    TRAVERSE_TRY(finish(byEnd[nextToDecide]));
  }
  return out;
}

}  // namespace traverse::images
