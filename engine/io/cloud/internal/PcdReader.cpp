// PCD reader: v0.7 and v0.6 headers; DATA ascii, binary (rows) and binary_compressed (LZF,
// one column per field). Points with a NaN coordinate (organized clouds) are skipped.
#include <algorithm>
#include <array>
#include <sstream>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"
#include "io/cloud/internal/Lzf.hpp"
#include "io/cloud/internal/TextTokens.hpp"

namespace traverse::cloudio {
namespace {

enum class PcdData { Ascii, Binary, Compressed };

struct PcdField {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  Scalar scalar = Scalar::F32;
  Target target = kNone;
  std::size_t offset = 0;  // within a binary row
};

Scalar pcdScalar(char type, std::size_t size) {
  if (type == 'F') return size == 4 ? Scalar::F32 : size == 8 ? Scalar::F64 : Scalar::Invalid;
  if (type == 'I') {
    return size == 1 ? Scalar::I8 : size == 2 ? Scalar::I16 : size == 4 ? Scalar::I32 : Scalar::Invalid;
  }
  if (type == 'U') {
    return size == 1 ? Scalar::U8 : size == 2 ? Scalar::U16 : size == 4 ? Scalar::U32 : Scalar::Invalid;
  }
  return Scalar::Invalid;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  for (std::string s; ss >> s;) w.push_back(s);
  return w;
}

bool toCount(const std::string& s, std::uint64_t& out) {
  double v = 0;
  if (!parseNumber(s.data(), s.data() + s.size(), v) || v < 0 || v > 1e13) return false;
  out = static_cast<std::uint64_t>(v);
  return static_cast<double>(out) == v;
}

class PcdReader final : public FormatReader {
 public:
  explicit PcdReader(std::unique_ptr<Input> in) : in_(std::move(in)) {}
  Status parseHeader();
  const CloudFileInfo& info() const override { return info_; }
  Status stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) override;

 private:
  Error bad(const std::string& what) const { return Error::format(in_->name() + ": " + what); }
  Status parseKeyword(const std::vector<std::string>& w);
  Status finishHeader();
  Status readAscii(ChunkBuilder& out, StreamTicker& tick);
  Status readBinary(ChunkBuilder& out, StreamTicker& tick);
  Status readCompressed(ChunkBuilder& out, StreamTicker& tick);
  Error truncated(std::uint64_t done) const {
    return bad("the file ends after " + std::to_string(done) + " of " +
               std::to_string(points_) + " points (truncated)");
  }

  std::unique_ptr<Input> in_;
  CloudFileInfo info_;
  std::vector<PcdField> fields_;
  std::vector<std::string> sizes_, types_, counts_;
  std::uint64_t width_ = 0, height_ = 1, points_ = 0;
  bool havePoints_ = false, haveWidth_ = false;
  std::string version_ = "0.7";
  PcdData data_ = PcdData::Ascii;
  std::size_t rowSize_ = 0;
  std::array<bool, kTargetCount> present_{};
  std::string scalarName_;
  std::uint64_t dataStart_ = 0;
};

Status PcdReader::parseKeyword(const std::vector<std::string>& w) {
  const std::string& k = w[0];
  auto rest = std::vector<std::string>(w.begin() + 1, w.end());
  if (k == "VERSION") {
    if (!rest.empty()) version_ = rest[0];
  } else if (k == "FIELDS" || k == "COLUMNS") {
    for (const auto& n : rest) fields_.push_back(PcdField{n});
  } else if (k == "SIZE") {
    sizes_ = rest;
  } else if (k == "TYPE") {
    types_ = rest;
  } else if (k == "COUNT") {
    counts_ = rest;
  } else if (k == "WIDTH") {
    if (rest.empty() || !toCount(rest[0], width_)) return bad("WIDTH is not a valid count");
    haveWidth_ = true;
  } else if (k == "HEIGHT") {
    if (rest.empty() || !toCount(rest[0], height_)) return bad("HEIGHT is not a valid count");
  } else if (k == "POINTS") {
    if (rest.empty() || !toCount(rest[0], points_)) return bad("POINTS is not a valid count");
    havePoints_ = true;
  } else if (k == "VIEWPOINT") {
    // A sensor pose; our clouds are already in their frame.
  } else {
    return bad("unknown PCD header keyword '" + k + "'");
  }
  return {};
}

Status PcdReader::finishHeader() {
  if (fields_.empty()) return bad("the PCD header has no FIELDS line");
  if (sizes_.size() != fields_.size() || types_.size() != fields_.size()) {
    return bad("the PCD header's SIZE or TYPE does not list one entry per field");
  }
  if (!counts_.empty() && counts_.size() != fields_.size()) {
    return bad("the PCD header's COUNT does not list one entry per field");
  }
  if (!havePoints_) points_ = width_ * height_;
  if (haveWidth_ && width_ * height_ != points_) {
    return bad("WIDTH x HEIGHT (" + std::to_string(width_ * height_) + ") differs from POINTS (" +
               std::to_string(points_) + ")");
  }
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    auto& f = fields_[i];
    std::uint64_t v = 0;
    if (!toCount(sizes_[i], v) || v == 0 || v > 8) return bad("field '" + f.name + "' has an invalid SIZE");
    f.size = static_cast<std::size_t>(v);
    f.type = types_[i].size() == 1 ? types_[i][0] : '?';
    if (!counts_.empty() && (!toCount(counts_[i], v) || v == 0 || v > 100000)) {
      return bad("field '" + f.name + "' has an invalid COUNT");
    }
    f.count = counts_.empty() ? 1 : static_cast<std::size_t>(v);
    f.scalar = pcdScalar(f.type, f.size);
    if (f.scalar == Scalar::Invalid) {
      return bad("field '" + f.name + "' has an unsupported TYPE/SIZE " + types_[i] + "/" + sizes_[i]);
    }
    f.offset = rowSize_;
    rowSize_ += f.size * f.count;
    info_.fileFields.push_back(f.name);
    if (f.count != 1 || f.name == "_") continue;
    const Target t = targetForName(f.name);
    if (t != kNone && !present_[t] && (t != kRgbPacked || f.size == 4)) {
      f.target = t;
      present_[t] = true;
    }
  }
  for (auto& f : fields_) {  // one generic scalar: the first field we do not know
    if (f.count == 1 && f.target == kNone && f.name != "_" && !present_[kTScalar]) {
      f.target = kTScalar;
      present_[kTScalar] = true;
      scalarName_ = f.name;
    }
  }
  if (!(present_[kR] && present_[kG] && present_[kB])) {
    for (auto& f : fields_) {
      if (f.target == kR || f.target == kG || f.target == kB) f.target = kNone;
    }
    present_[kR] = present_[kG] = present_[kB] = false;
  }
  if (!present_[kX] || !present_[kY] || !present_[kZ]) return bad("the PCD file lacks an x, y or z field");
  info_.fields = fieldsForTargets(present_);
  info_.pointCount = static_cast<std::size_t>(points_);
  return {};
}

Status PcdReader::parseHeader() {
  info_.format = CloudFormat::Pcd;
  info_.fileSize = in_->size();
  std::string line;
  for (int lineNo = 1;; ++lineNo) {
    if (!in_->readLine(line)) return bad("the PCD header has no DATA line (truncated)");
    if (line.size() > 100000 || lineNo > 1000) return bad("the PCD header is not terminated");
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "DATA") {
      const std::string d = w.size() > 1 ? w[1] : "";
      if (d == "ascii") data_ = PcdData::Ascii;
      else if (d == "binary") data_ = PcdData::Binary;
      else if (d == "binary_compressed") data_ = PcdData::Compressed;
      else return bad("unknown PCD DATA kind '" + d + "'");
      info_.formatDetail = "PCD " + version_ + " " + d;
      break;
    }
    TRAVERSE_TRY(parseKeyword(w));
  }
  dataStart_ = in_->tell();
  TRAVERSE_TRY(finishHeader());
  if (data_ == PcdData::Binary && points_ > (in_->size() - dataStart_) / rowSize_) {
    return bad("the header announces " + std::to_string(points_) + " points but the file holds " +
               "only " + std::to_string((in_->size() - dataStart_) / rowSize_) + " (truncated)");
  }
  return {};
}

Status PcdReader::readAscii(ChunkBuilder& out, StreamTicker& tick) {
  TextTokens text(*in_);
  std::string line;
  PointValues v{};
  for (std::uint64_t r = 0; r < points_; ++r) {
    if (!text.nextLine(line)) return truncated(r);
    const char* p = line.data();
    const char* end = p + line.size();
    for (const auto& f : fields_) {
      for (std::size_t c = 0; c < f.count; ++c) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
        const char* b = p;
        while (p < end && *p != ' ' && *p != '\t' && *p != '\r') ++p;
        double x = 0;
        if (b == p) return bad("point " + std::to_string(r) + " has too few values");
        if (!parseNumber(b, p, x)) {
          return bad("point " + std::to_string(r) + " has a value that is not a number");
        }
        if (c == 0 && f.target != kNone) {
          // PCL writes a float "rgb" in ascii as its uint32 bits; others print the float.
          const bool integer = std::all_of(b, p, [](char ch) { return ch >= '0' && ch <= '9'; });
          if (f.target == kRgbPacked && f.type == 'F' && !integer) {
            const float fl = static_cast<float>(x);
            std::uint32_t bits = 0;
            std::memcpy(&bits, &fl, 4);
            x = bits & 0xFFFFFF;
          } else if (f.target == kRgbPacked) {
            x = static_cast<double>(static_cast<std::uint32_t>(x) & 0xFFFFFF);
          }
          v[f.target] = x;
        }
      }
    }
    TRAVERSE_TRY(out.add(v));
    if ((r & 0xFFFF) == 0) TRAVERSE_TRY(tick.tick());
  }
  return {};
}

inline double loadField(const std::uint8_t* p, const PcdField& f) {
  if (f.target == kRgbPacked) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, p, 4);
    return bits & 0xFFFFFF;
  }
  return loadScalar(p, f.scalar, !hostIsLittleEndian());
}

Status PcdReader::readBinary(ChunkBuilder& out, StreamTicker& tick) {
  std::vector<const PcdField*> used;
  for (const auto& f : fields_) if (f.target != kNone) used.push_back(&f);
  const std::size_t rowsPerBlock = std::max<std::size_t>(1, (4u << 20) / rowSize_);
  std::vector<std::uint8_t> block(rowsPerBlock * rowSize_);
  PointValues v{};
  for (std::uint64_t done = 0; done < points_;) {
    const auto rows = static_cast<std::size_t>(std::min<std::uint64_t>(rowsPerBlock, points_ - done));
    const std::size_t full = in_->read(block.data(), rows * rowSize_) / rowSize_;
    for (std::size_t r = 0; r < full; ++r) {
      const std::uint8_t* row = block.data() + r * rowSize_;
      for (const PcdField* f : used) v[f->target] = loadField(row + f->offset, *f);
      TRAVERSE_TRY(out.add(v));
    }
    if (full < rows) return truncated(done + full);
    done += rows;
    TRAVERSE_TRY(tick.tick());
  }
  return {};
}

Status PcdReader::readCompressed(ChunkBuilder& out, StreamTicker& tick) {
  std::uint32_t sizes[2] = {0, 0};
  if (in_->read(sizes, 8) != 8) return bad("the compressed body has no size words (truncated)");
  if (!hostIsLittleEndian()) return Error::unsupported(in_->name() + ": big-endian hosts are not supported");
  const std::uint64_t expect = points_ * rowSize_;
  if (sizes[1] != expect) {
    return bad("the compressed body unpacks to " + std::to_string(sizes[1]) + " bytes but " +
               std::to_string(points_) + " points need " + std::to_string(expect));
  }
  if (sizes[0] > in_->size() - in_->tell()) {
    return bad("the compressed body is " + std::to_string(sizes[0]) + " bytes but the file holds " +
               "only " + std::to_string(in_->size() - in_->tell()) + " (truncated)");
  }
  std::vector<std::uint8_t> packed(sizes[0]);
  in_->read(packed.data(), packed.size());
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(expect));
  if (!lzfDecompress(packed.data(), packed.size(), raw.data(), raw.size())) {
    return bad("the LZF-compressed body is corrupt");
  }
  packed = {};
  // Column-wise: field k's values for all points start at points * (sum of earlier sizes).
  std::vector<std::pair<const PcdField*, const std::uint8_t*>> cols;
  for (const auto& f : fields_) {
    if (f.target != kNone) cols.emplace_back(&f, raw.data() + f.offset * points_);
  }
  PointValues v{};
  for (std::uint64_t r = 0; r < points_; ++r) {
    for (const auto& [f, base] : cols) v[f->target] = loadField(base + r * f->size * f->count, *f);
    TRAVERSE_TRY(out.add(v));
    if ((r & 0xFFFF) == 0) TRAVERSE_TRY(tick.tick());
  }
  return {};
}

Status PcdReader::stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) {
  in_->seek(dataStart_);
  StreamTicker tick(p, *in_, "reading PCD");
  ChunkBuilder out(present_, scalarName_, sink, chunkPoints);
  if (data_ == PcdData::Ascii) TRAVERSE_TRY(readAscii(out, tick));
  if (data_ == PcdData::Binary) TRAVERSE_TRY(readBinary(out, tick));
  if (data_ == PcdData::Compressed) TRAVERSE_TRY(readCompressed(out, tick));
  TRAVERSE_TRY(out.flush());
  p.report(1.0, "reading PCD");
  return {};
}

}  // namespace

Result<ReaderPtr> openPcdReader(std::unique_ptr<Input> in) {
  auto r = std::make_unique<PcdReader>(std::move(in));
  TRAVERSE_TRY(r->parseHeader());
  return ReaderPtr(std::move(r));
}

}  // namespace traverse::cloudio
