#include "bim/internal/Step.hpp"

#include <cstdio>
#include <sstream>

namespace traverse::bim::internal {

std::string StepFile::add(const std::string& type, const std::string& args) {
  const std::string ref = "#" + std::to_string(lines_.size() + 1);
  lines_.push_back(ref + "=" + type + "(" + args + ");");
  return ref;
}

std::string StepFile::text(const std::string& fileName, const std::string& timestamp,
                           const std::string& schema, const std::string& viewDefinition) const {
  std::ostringstream s;
  s << "ISO-10303-21;\nHEADER;\n"
    << "FILE_DESCRIPTION(('ViewDefinition [" << viewDefinition << "]'),'2;1');\n"
    << "FILE_NAME(" << stepString(fileName) << "," << stepString(timestamp)
    << ",(''),(''),'Traverse','Traverse','');\n"
    << "FILE_SCHEMA((" << stepString(schema) << "));\nENDSEC;\nDATA;\n";
  for (const auto& l : lines_) s << l << '\n';
  s << "ENDSEC;\nEND-ISO-10303-21;\n";
  return s.str();
}

std::string stepReal(double v) {
  if (v == 0.0) return "0.";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10G", v);
  std::string s = buf;
  const auto e = s.find('E');
  const std::string mantissa = s.substr(0, e);
  const std::string exponent = e == std::string::npos ? "" : s.substr(e);
  return mantissa + (mantissa.find('.') == std::string::npos ? "." : "") + exponent;
}

std::string stepString(const std::string& utf8) {
  std::string out = "'";
  for (std::size_t i = 0; i < utf8.size(); ++i) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    if (c == '\'') {
      out += "''";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else if (c >= 0xc0 && c < 0xf0) {  // two- or three-byte UTF-8 as UTF-16
      unsigned code = c >= 0xe0 ? c & 0x0f : c & 0x1f;
      const int more = c >= 0xe0 ? 2 : 1;
      for (int k = 0; k < more && i + 1 < utf8.size(); ++k) {
        code = (code << 6) | (static_cast<unsigned char>(utf8[++i]) & 0x3f);
      }
      char buf[16];
      std::snprintf(buf, sizeof buf, "\\X2\\%04X\\X0\\", code);
      out += buf;
    } else {
      out += '?';
    }
  }
  return out + "'";
}

std::string stepList(const std::vector<std::string>& items) {
  std::string s = "(";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? "," : "") + items[i];
  return s + ")";
}

std::string stepPoint3(const Eigen::Vector3d& p) {
  return stepList({stepReal(p.x()), stepReal(p.y()), stepReal(p.z())});
}

std::string stepPoint2(const Eigen::Vector2d& p) { return stepList({stepReal(p.x()), stepReal(p.y())}); }

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::string ifcGuid(const std::string& key) {
  // 128 bits from two FNV-1a hashes of the key, mixed; encoded as IFC's 22 characters: the
  // first carries 2 bits, the other 21 six each.
  std::uint64_t h1 = 0xcbf29ce484222325ULL, h2 = 0x84222325cbf29ce4ULL;
  for (unsigned char c : key) {
    h1 = (h1 ^ c) * 0x100000001b3ULL;
    h2 = (h2 ^ c) * 0x100000001b3ULL + 7;
  }
  const std::uint64_t hi = splitmix(h1), lo = splitmix(h2 ^ hi);
  static const char* kAlphabet = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
  std::string out(22, '0');
  // bits 127..126 first, then 6-bit groups.
  auto bit = [&](int b) -> unsigned { return b >= 64 ? (hi >> (b - 64)) & 1u : (lo >> b) & 1u; };
  out[0] = kAlphabet[(bit(127) << 1) | bit(126)];
  for (int k = 0; k < 21; ++k) {
    unsigned v = 0;
    for (int j = 0; j < 6; ++j) v = (v << 1) | bit(125 - 6 * k - j);
    out[k + 1] = kAlphabet[v];
  }
  return out;
}

}  // namespace traverse::bim::internal
