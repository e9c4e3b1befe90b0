#include "images/ImageSelection.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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

// A frame that is the best so far of one (span, camera) candidate set, ready to be written.
struct Best {
  double stamp = 0.0, score = -1.0;
  std::vector<std::uint8_t> bytes;
  std::string extension = ".jpg";
};

struct CandidateSet {
  std::vector<ImageCandidate> candidates;
  Best best;
};

struct Slot {  // one (span, camera)
  CandidateSet inSpan, near;
};

struct Frame {
  double stamp = 0.0, score = 0.0;
  std::vector<std::uint8_t> bytes;  // encoded, as it will be written
  std::string extension;
};

bool startsWith(const std::vector<std::uint8_t>& b, std::initializer_list<std::uint8_t> magic) {
  return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
}

// Decodes and scores one message; the bytes it would be written as come with it.
Result<Frame> scoreMessage(const BagMessageView& m, const CameraTopic& cam, double stamp,
                           const SelectionSettings& s) {
  const std::string name = cam.topic + " frame at " + stampText(stamp) + " s";
  Frame f;
  f.stamp = stamp;
  if (cam.type == kCompressed) {
    auto image = ros::decode<msg::CompressedImage>(m.data, m.size);
    if (!image) return Error::format(name + ": " + image.error().message);
    auto score = focusScore(*image, name, s.focus);
    if (!score) return score.error();
    f.score = *score;
    f.bytes = std::move(image->data);
    f.extension = startsWith(f.bytes, {0x89, 'P', 'N', 'G'}) ? ".png" : ".jpg";
    return f;
  }
  auto image = ros::decode<msg::Image>(m.data, m.size);
  if (!image) return Error::format(name + ": " + image.error().message);
  auto score = focusScore(*image, name, s.focus);
  if (!score) return score.error();
  f.score = *score;
  auto jpeg = encodeJpeg(*image, name, s.jpegQuality);
  if (!jpeg) return jpeg.error();
  f.bytes = std::move(*jpeg);
  f.extension = ".jpg";
  return f;
}

void offer(CandidateSet& set, const Frame& f) {
  set.candidates.push_back({f.stamp, f.score});
  if (f.score > set.best.score) set.best = {f.stamp, f.score, f.bytes, f.extension};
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

  BagQuery query;
  std::map<std::string, std::size_t> camOf;
  for (std::size_t c = 0; c < cams.size(); ++c) {
    query.topics.insert(cams[c].topic);
    camOf[cams[c].topic] = c;
  }
  const double total = std::max<double>(1.0, static_cast<double>(bag.count(query)));
  const double w = settings.nearWindow;
  std::vector<std::vector<Slot>> slots(spans.size(), std::vector<Slot>(cams.size()));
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
    std::vector<std::size_t> relevant;
    for (std::size_t k = 0; k < spans.size(); ++k) {
      if (stamp >= spans[k].from - w && stamp <= spans[k].to + w) relevant.push_back(k);
    }
    if (relevant.empty()) return Status::success();
    auto frame = scoreMessage(m, cams[c], stamp, settings);
    if (!frame) {
      progress.warn(frame.error().message + "; the frame is skipped");
      return Status::success();
    }
    for (std::size_t k : relevant) {
      const bool inside = stamp >= spans[k].from && stamp <= spans[k].to;
      offer(inside ? slots[k][c].inSpan : slots[k][c].near, *frame);
    }
    return Status::success();
  });
  if (!st) return st.error();

  if (!outDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(outDir + "/images", ec);
    if (ec) return Error::io(outDir + "/images: cannot be created (" + ec.message() + ")");
  }
  for (std::size_t k = 0; k < spans.size(); ++k) {
    for (std::size_t c = 0; c < cams.size(); ++c) {
      auto& slot = slots[k][c];
      CandidateSet& set = slot.inSpan.candidates.empty() ? slot.near : slot.inSpan;
      if (set.candidates.empty()) continue;
      ImageChoice choice;
      choice.camera = cams[c].camera;
      choice.topic = cams[c].topic;
      choice.stamp = set.best.stamp;
      choice.score = set.best.score;
      choice.candidates = std::move(set.candidates);
      std::sort(choice.candidates.begin(), choice.candidates.end(),
                [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
      if (!outDir.empty()) {
        choice.file = fileName(spans[k].id, choice.camera, set.best.extension);
        TRAVERSE_TRY(writeBytes(outDir + "/" + choice.file, set.best.bytes));
      }
      set.best.bytes.clear();
      out[k].push_back(std::move(choice));
    }
  }
  return out;
}

}  // namespace traverse::images
