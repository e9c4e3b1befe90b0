// XYZ/CSV text reader: one point per line, values separated by whitespace, commas or
// semicolons; '#' and '//' comment lines; an optional first line naming the columns.
#include <algorithm>
#include <array>
#include <cctype>

#include "io/cloud/internal/Fields.hpp"
#include "io/cloud/internal/Formats.hpp"

namespace traverse::cloudio {
namespace {

bool isSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

struct Token {
  const char* b;
  const char* e;
};

void splitLine(const std::string& line, std::vector<Token>& out) {
  out.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && isSeparator(*p)) ++p;
    if (p == end) break;
    const char* b = p;
    while (p < end && !isSeparator(*p)) ++p;
    out.push_back({b, p});
  }
}

bool isComment(const std::string& line) {
  const auto at = line.find_first_not_of(" \t");
  if (at == std::string::npos) return true;  // blank lines count as comments
  return line[at] == '#' || line.compare(at, 2, "//") == 0;
}

class XyzReader final : public FormatReader {
 public:
  explicit XyzReader(std::unique_ptr<Input> in) : in_(std::move(in)) {}
  Status parseHeader();
  const CloudFileInfo& info() const override { return info_; }
  Status stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) override;

 private:
  Error bad(const std::string& what) const { return Error::format(in_->name() + ": " + what); }
  void mapColumns(const std::vector<std::string>& names);

  std::unique_ptr<Input> in_;
  CloudFileInfo info_;
  std::vector<Target> columns_;
  std::array<bool, kTargetCount> present_{};
  std::string scalarName_;
  std::uint64_t dataStart_ = 0;
};

void XyzReader::mapColumns(const std::vector<std::string>& names) {
  columns_.assign(names.size(), kNone);
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string n = names[i];
    if (!n.empty() && n.front() == '/') n.erase(0, n.find_first_not_of('/'));  // "//X"
    const Target t = targetForName(n);
    if (t != kNone && !present_[t]) {
      columns_[i] = t;
      present_[t] = true;
    } else if (t == kNone && !present_[kTScalar]) {
      columns_[i] = kTScalar;
      present_[kTScalar] = true;
      scalarName_ = n;
    }
  }
  info_.fileFields = names;
}

Status XyzReader::parseHeader() {
  info_.format = CloudFormat::Xyz;
  info_.fileSize = in_->size();
  std::string line;
  std::vector<Token> tokens;
  bool first = true;
  std::uint64_t lineStart = 0;
  std::size_t count = 0;
  std::size_t firstColumns = 0;
  for (long lineNo = 1;; ++lineNo) {
    lineStart = in_->tell();
    if (!in_->readLine(line)) break;
    if (isComment(line)) {
      // A CloudCompare "//X,Y,Z" line names the columns.
      const auto at = line.find_first_not_of(" \t");
      if (!(first && at != std::string::npos && line.compare(at, 2, "//") == 0 &&
            line.size() > at + 2 && std::isalpha(static_cast<unsigned char>(line[at + 2])))) {
        continue;
      }
      line = line.substr(at + 2);
    }
    splitLine(line, tokens);
    double v = 0;
    const bool numeric = std::all_of(tokens.begin(), tokens.end(),
                                     [&](const Token& t) { return parseNumber(t.b, t.e, v); });
    if (first) {
      first = false;
      if (!numeric) {
        std::vector<std::string> names;
        for (const auto& t : tokens) names.emplace_back(t.b, t.e);
        mapColumns(names);
        dataStart_ = in_->tell();
        continue;
      }
      dataStart_ = lineStart;
      firstColumns = tokens.size();
    } else if (!numeric && count == 0 && columns_.empty()) {
      return bad("line " + std::to_string(lineNo) + " is not a row of numbers");
    }
    if (count == 0 && firstColumns == 0) firstColumns = tokens.size();
    ++count;
  }
  if (columns_.empty()) {
    if (firstColumns < 3) {
      return bad(count == 0 ? "holds no points" : "the first row has fewer than 3 values");
    }
    // No header: x y z, then intensity (4), r g b (6), intensity r g b (7), or CloudCompare's
    // r g b scalar (7 with colours first is ambiguous; we follow "x y z i r g b").
    std::vector<std::string> names = {"x", "y", "z"};
    if (firstColumns == 4 || firstColumns >= 7) names.push_back("intensity");
    if (firstColumns >= 6) names.insert(names.end(), {"r", "g", "b"});
    mapColumns(names);
  }
  if (!present_[kX] || !present_[kY] || !present_[kZ]) {
    return bad("its column header names no x, y and z columns");
  }
  if (!(present_[kR] && present_[kG] && present_[kB])) {
    for (auto& c : columns_) {
      if (c == kR || c == kG || c == kB) c = kNone;
    }
    present_[kR] = present_[kG] = present_[kB] = false;
  }
  info_.fields = fieldsForTargets(present_);
  info_.pointCount = count;
  info_.formatDetail = "XYZ text, " + std::to_string(columns_.size()) + " columns";
  return {};
}

Status XyzReader::stream(const CloudChunkSink& sink, std::size_t chunkPoints, const Progress& p) {
  in_->seek(dataStart_);
  StreamTicker tick(p, *in_, "reading XYZ");
  ChunkBuilder out(present_, scalarName_, sink, chunkPoints);
  std::string line;
  std::vector<Token> tokens;
  PointValues v{};
  for (long n = 0; in_->readLine(line); ++n) {
    if (isComment(line)) continue;
    splitLine(line, tokens);
    if (tokens.size() < 3) {
      return bad("row " + std::to_string(out.added() + 1) + " has fewer than 3 values");
    }
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      const Target t = columns_[i];
      if (t == kNone) continue;
      if (i >= tokens.size()) {
        v[t] = 0.0;
        continue;
      }
      if (!parseNumber(tokens[i].b, tokens[i].e, v[t])) {
        return bad("row " + std::to_string(out.added() + 1) + " value '" +
                   std::string(tokens[i].b, tokens[i].e).substr(0, 32) + "' is not a number");
      }
    }
    TRAVERSE_TRY(out.add(v));
    if ((n & 0xFFFF) == 0) TRAVERSE_TRY(tick.tick());
  }
  TRAVERSE_TRY(out.flush());
  p.report(1.0, "reading XYZ");
  return {};
}

}  // namespace

Result<ReaderPtr> openXyzReader(std::unique_ptr<Input> in) {
  auto r = std::make_unique<XyzReader>(std::move(in));
  TRAVERSE_TRY(r->parseHeader());
  return ReaderPtr(std::move(r));
}

}  // namespace traverse::cloudio
