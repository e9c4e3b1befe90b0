// PLY reader: ascii, binary_little_endian and binary_big_endian; the vertex element with any
// property order and types; other elements (faces with list properties) are skipped.
#include <algorithm>
#include <array>
#include <limits>
#include <sstream>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"
#include "io/cloud/internal/TextTokens.hpp"

namespace traverse::cloudio {
namespace {

enum class PlyEncoding { Ascii, BinaryLe, BinaryBe };

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::Invalid;
  bool isList = false;
  Scalar countType = Scalar::Invalid;
  Target target = kNone;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  bool fixedSize() const {
    return std::none_of(props.begin(), props.end(), [](const PlyProperty& p) { return p.isList; });
  }
  std::size_t stride() const {
    std::size_t s = 0;
    for (const auto& p : props) s += scalarSize(p.type);
    return s;
  }
};

class PlyReader final : public FormatReader {
 public:
  explicit PlyReader(std::unique_ptr<Input> in) : in_(std::move(in)) {}
  Status parseHeader();
  const CloudFileInfo& info() const override { return info_; }
  Status stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) override;

 private:
  Error bad(const std::string& what) const { return Error::format(in_->name() + ": " + what); }
  Status parseLine(const std::string& line, int lineNo);
  void mapVertexProperties();
  Status skipElement(const PlyElement& e, TextTokens* text);
  Status readBinaryVertices(const PlyElement& e, ChunkBuilder& out, StreamTicker& tick);
  Status readListVertices(const PlyElement& e, ChunkBuilder& out, StreamTicker& tick);
  Status readAsciiVertices(const PlyElement& e, TextTokens& text, ChunkBuilder& out,
                           StreamTicker& tick);
  Error truncated(std::uint64_t done, std::uint64_t total, const std::string& what) const {
    return bad("the file ends after " + std::to_string(done) + " of " + std::to_string(total) +
               " " + what + " (truncated)");
  }

  std::unique_ptr<Input> in_;
  CloudFileInfo info_;
  PlyEncoding encoding_ = PlyEncoding::Ascii;
  std::vector<PlyElement> elements_;
  int vertexIndex_ = -1;
  std::array<bool, kTargetCount> present_{};
  std::string scalarName_;
  std::uint64_t dataStart_ = 0;
};

Status PlyReader::parseLine(const std::string& line, int lineNo) {
  std::istringstream ss(line);
  std::string key;
  ss >> key;
  const std::string where = " (header line " + std::to_string(lineNo) + ")";
  if (key.empty() || key == "comment" || key == "obj_info") return {};
  if (key == "format") {
    std::string enc, ver;
    ss >> enc >> ver;
    if (enc == "ascii") encoding_ = PlyEncoding::Ascii;
    else if (enc == "binary_little_endian") encoding_ = PlyEncoding::BinaryLe;
    else if (enc == "binary_big_endian") encoding_ = PlyEncoding::BinaryBe;
    else return bad("unknown PLY format '" + enc + "'" + where);
    info_.formatDetail = "PLY " + enc + " " + ver;
    return {};
  }
  if (key == "element") {
    PlyElement e;
    std::string count;
    ss >> e.name >> count;
    double c = 0;
    if (e.name.empty() || !parseNumber(count.data(), count.data() + count.size(), c) || c < 0 ||
        c > 1e15 || c != static_cast<double>(static_cast<std::uint64_t>(c))) {
      return bad("element line has no valid count" + where);
    }
    e.count = static_cast<std::uint64_t>(c);
    elements_.push_back(std::move(e));
    return {};
  }
  if (key == "property") {
    if (elements_.empty()) return bad("property before any element" + where);
    PlyProperty p;
    std::string type;
    ss >> type;
    if (type == "list") {
      std::string ct, it;
      ss >> ct >> it >> p.name;
      p.isList = true;
      p.countType = plyScalar(ct);
      p.type = plyScalar(it);
      if (p.countType == Scalar::Invalid || p.countType == Scalar::F32 ||
          p.countType == Scalar::F64) {
        return bad("list property has an invalid count type '" + ct + "'" + where);
      }
    } else {
      ss >> p.name;
      p.type = plyScalar(type);
    }
    if (p.type == Scalar::Invalid) return bad("property has an unknown type" + where);
    if (p.name.empty()) return bad("property has no name" + where);
    elements_.back().props.push_back(std::move(p));
    return {};
  }
  return bad("unknown header keyword '" + key + "'" + where);
}

void PlyReader::mapVertexProperties() {
  auto& props = elements_[static_cast<std::size_t>(vertexIndex_)].props;
  for (auto& p : props) {
    if (p.isList) continue;
    const Target t = targetForName(p.name);
    if (t != kNone && !present_[t]) {
      p.target = t;
      present_[t] = true;
    }
  }
  // One generic scalar: a CloudCompare "scalar_*" field first, else the first unknown one.
  auto pick = [&](bool wantPrefix) {
    for (auto& p : props) {
      if (p.isList || p.target != kNone || present_[kTScalar]) continue;
      if (wantPrefix && p.name.rfind("scalar_", 0) != 0) continue;
      p.target = kTScalar;
      present_[kTScalar] = true;
      scalarName_ = wantPrefix ? p.name.substr(7) : p.name;
    }
  };
  pick(true);
  pick(false);
  if (!(present_[kR] && present_[kG] && present_[kB])) {
    for (auto& p : props) {
      if (p.target == kR || p.target == kG || p.target == kB) p.target = kNone;
    }
    present_[kR] = present_[kG] = present_[kB] = false;
  }
  info_.fields = fieldsForTargets(present_);
  for (const auto& p : props) info_.fileFields.push_back(p.name);
}

Status PlyReader::parseHeader() {
  info_.format = CloudFormat::Ply;
  info_.fileSize = in_->size();
  std::string line;
  if (!in_->readLine(line) || line != "ply") return bad("not a PLY file (no 'ply' first line)");
  bool ended = false;
  for (int lineNo = 2; in_->readLine(line); ++lineNo) {
    if (line.size() > 4096 || lineNo > 100000) return bad("PLY header is not terminated");
    if (line.rfind("end_header", 0) == 0) {
      ended = true;
      break;
    }
    TRAVERSE_TRY(parseLine(line, lineNo));
  }
  if (!ended) return bad("the PLY header has no end_header line (truncated)");
  if (info_.formatDetail.empty()) return bad("the PLY header has no format line");
  dataStart_ = in_->tell();
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    if (elements_[i].name == "vertex") vertexIndex_ = static_cast<int>(i);
  }
  if (vertexIndex_ < 0) return bad("the PLY file has no vertex element");
  mapVertexProperties();
  if (!present_[kX] || !present_[kY] || !present_[kZ]) {
    return bad("the vertex element lacks an x, y or z property");
  }
  const auto& v = elements_[static_cast<std::size_t>(vertexIndex_)];
  info_.pointCount = static_cast<std::size_t>(v.count);
  if (encoding_ != PlyEncoding::Ascii && v.fixedSize() && vertexIndex_ == 0 &&
      v.count > (in_->size() - dataStart_) / std::max<std::size_t>(1, v.stride())) {
    return bad("the header announces " + std::to_string(v.count) + " vertices but the file " +
               "holds only " + std::to_string((in_->size() - dataStart_) / v.stride()) +
               " (truncated)");
  }
  return {};
}

Status PlyReader::skipElement(const PlyElement& e, TextTokens* text) {
  if (text) {
    for (std::uint64_t r = 0; r < e.count; ++r) {
      for (const auto& p : e.props) {
        std::uint64_t n = 1;
        if (p.isList) {
          double c = 0;
          if (!text->nextNumber(c) || c < 0 || c > 1e9) return truncated(r, e.count, e.name + " rows");
          n = static_cast<std::uint64_t>(c);
        }
        for (std::uint64_t k = 0; k < n; ++k) {
          if (!text->skip()) return truncated(r, e.count, e.name + " rows");
        }
      }
    }
    return {};
  }
  const bool swap = (encoding_ == PlyEncoding::BinaryBe) == hostIsLittleEndian();
  if (e.fixedSize()) {
    const std::uint64_t bytes = e.count * e.stride();
    if (e.stride() && e.count > (in_->size() - in_->tell()) / e.stride()) {
      return truncated(0, e.count, e.name + " rows");
    }
    in_->seek(in_->tell() + bytes);
    return {};
  }
  std::uint8_t b[8];
  for (std::uint64_t r = 0; r < e.count; ++r) {
    for (const auto& p : e.props) {
      std::uint64_t n = 1;
      if (p.isList) {
        const std::size_t cs = scalarSize(p.countType);
        if (in_->read(b, cs) != cs) return truncated(r, e.count, e.name + " rows");
        const double c = loadScalar(b, p.countType, swap);
        if (c < 0) return bad(e.name + " row " + std::to_string(r) + " has a negative list size");
        n = static_cast<std::uint64_t>(c);
      }
      const std::uint64_t skip = n * scalarSize(p.type);
      if (skip > in_->size() - in_->tell()) return truncated(r, e.count, e.name + " rows");
      in_->seek(in_->tell() + skip);
    }
  }
  return {};
}

Status PlyReader::readBinaryVertices(const PlyElement& e, ChunkBuilder& out, StreamTicker& tick) {
  const bool swap = (encoding_ == PlyEncoding::BinaryBe) == hostIsLittleEndian();
  struct Slot { std::size_t offset; Scalar type; Target target; };
  std::vector<Slot> slots;
  std::size_t offset = 0;
  for (const auto& p : e.props) {
    if (p.target != kNone) slots.push_back({offset, p.type, p.target});
    offset += scalarSize(p.type);
  }
  const std::size_t stride = std::max<std::size_t>(1, e.stride());
  const std::size_t rowsPerBlock = std::max<std::size_t>(1, (4u << 20) / stride);
  std::vector<std::uint8_t> block(rowsPerBlock * stride);
  PointValues v{};
  for (std::uint64_t done = 0; done < e.count;) {
    const std::size_t rows = static_cast<std::size_t>(std::min<std::uint64_t>(rowsPerBlock, e.count - done));
    const std::size_t got = in_->read(block.data(), rows * stride);
    const std::size_t full = got / stride;
    for (std::size_t r = 0; r < full; ++r) {
      const std::uint8_t* row = block.data() + r * stride;
      for (const auto& s : slots) v[s.target] = loadScalar(row + s.offset, s.type, swap);
      TRAVERSE_TRY(out.add(v));
    }
    if (full < rows) return truncated(done + full, e.count, "vertices");
    done += rows;
    TRAVERSE_TRY(tick.tick());
  }
  return {};
}

Status PlyReader::readListVertices(const PlyElement& e, ChunkBuilder& out, StreamTicker& tick) {
  const bool swap = (encoding_ == PlyEncoding::BinaryBe) == hostIsLittleEndian();
  std::uint8_t b[8];
  PointValues v{};
  for (std::uint64_t r = 0; r < e.count; ++r) {
    for (const auto& p : e.props) {
      if (p.isList) {
        const std::size_t cs = scalarSize(p.countType);
        if (in_->read(b, cs) != cs) return truncated(r, e.count, "vertices");
        const double c = loadScalar(b, p.countType, swap);
        const std::uint64_t skip = static_cast<std::uint64_t>(std::max(0.0, c)) * scalarSize(p.type);
        if (skip > in_->size() - in_->tell()) return truncated(r, e.count, "vertices");
        in_->seek(in_->tell() + skip);
        continue;
      }
      const std::size_t n = scalarSize(p.type);
      if (in_->read(b, n) != n) return truncated(r, e.count, "vertices");
      if (p.target != kNone) v[p.target] = loadScalar(b, p.type, swap);
    }
    TRAVERSE_TRY(out.add(v));
    if ((r & 0xFFFF) == 0) TRAVERSE_TRY(tick.tick());
  }
  return {};
}

Status PlyReader::readAsciiVertices(const PlyElement& e, TextTokens& text, ChunkBuilder& out,
                                    StreamTicker& tick) {
  PointValues v{};
  for (std::uint64_t r = 0; r < e.count; ++r) {
    for (const auto& p : e.props) {
      std::uint64_t n = 1;
      double x = 0;
      if (p.isList) {
        if (!text.nextNumber(x) || x < 0) return truncated(r, e.count, "vertices");
        n = static_cast<std::uint64_t>(x);
        for (std::uint64_t k = 0; k < n; ++k) {
          if (!text.skip()) return truncated(r, e.count, "vertices");
        }
        continue;
      }
      if (!text.nextNumber(x)) {
        if (text.atEnd()) return truncated(r, e.count, "vertices");
        return bad("vertex " + std::to_string(r) + " has a value that is not a number (line " +
                   std::to_string(text.lineNumber()) + ")");
      }
      if (p.target != kNone) v[p.target] = x;
    }
    TRAVERSE_TRY(out.add(v));
    if ((r & 0xFFFF) == 0) TRAVERSE_TRY(tick.tick());
  }
  return {};
}

Status PlyReader::stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) {
  in_->seek(dataStart_);
  StreamTicker tick(p, *in_, "reading PLY");
  ChunkBuilder out(present_, scalarName_, sink, chunkPoints);
  std::unique_ptr<TextTokens> text;
  if (encoding_ == PlyEncoding::Ascii) text = std::make_unique<TextTokens>(*in_);
  for (int i = 0; i < vertexIndex_; ++i) {
    TRAVERSE_TRY(skipElement(elements_[static_cast<std::size_t>(i)], text.get()));
  }
  const auto& v = elements_[static_cast<std::size_t>(vertexIndex_)];
  if (text) {
    TRAVERSE_TRY(readAsciiVertices(v, *text, out, tick));
  } else if (v.fixedSize()) {
    TRAVERSE_TRY(readBinaryVertices(v, out, tick));
  } else {
    TRAVERSE_TRY(readListVertices(v, out, tick));
  }
  TRAVERSE_TRY(out.flush());
  p.report(1.0, "reading PLY");
  return {};
}

}  // namespace

Result<ReaderPtr> openPlyReader(std::unique_ptr<Input> in) {
  auto r = std::make_unique<PlyReader>(std::move(in));
  TRAVERSE_TRY(r->parseHeader());
  return ReaderPtr(std::move(r));
}

}  // namespace traverse::cloudio
