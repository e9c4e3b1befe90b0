#include "sensors/VelodyneCalibration.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

#include "core/TextFile.hpp"

namespace traverse::sensors {
namespace {

constexpr double kDeg = M_PI / 180.0;

VelodyneCalibration fromTable(const double* elevationDeg, const double* azimuthOffsetDeg,
                              int n) {
  VelodyneCalibration c;
  c.lasers.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& l = c.lasers[static_cast<std::size_t>(i)];
    l.laserId = i;
    l.vertCorrection = elevationDeg[i] * kDeg;
    // The manuals give the azimuth offset added to the azimuth; the ROS files store
    // rot_correction, which is subtracted.
    l.rotCorrection = azimuthOffsetDeg ? -azimuthOffsetDeg[i] * kDeg : 0.0;
  }
  c.assignRings();
  return c;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Splits "a: 1, b: 2" (braces already removed) into key/value pairs.
bool parsePairs(const std::string& text, std::map<std::string, double>& out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    if (item.empty()) continue;
    const auto colon = item.find(':');
    if (colon == std::string::npos) return false;
    const std::string key = trim(item.substr(0, colon));
    const std::string value = trim(item.substr(colon + 1));
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v)) return false;
    out[key] = v;
  }
  return true;
}

LaserCorrection toLaser(const std::map<std::string, double>& m) {
  auto get = [&](const char* k, double d) {
    const auto it = m.find(k);
    return it == m.end() ? d : it->second;
  };
  LaserCorrection l;
  l.laserId = static_cast<int>(get("laser_id", -1));
  l.rotCorrection = get("rot_correction", 0);
  l.vertCorrection = get("vert_correction", 0);
  l.distCorrection = get("dist_correction", 0);
  l.distCorrectionX = get("dist_correction_x", 0);
  l.distCorrectionY = get("dist_correction_y", 0);
  l.twoPointCorrection = m.count("dist_correction_x") > 0;
  l.vertOffsetCorrection = get("vert_offset_correction", 0);
  l.horizOffsetCorrection = get("horiz_offset_correction", 0);
  l.focalDistance = get("focal_distance", 0);
  l.focalSlope = get("focal_slope", 0);
  l.minIntensity = get("min_intensity", 0);
  l.maxIntensity = get("max_intensity", 255);
  return l;
}

}  // namespace

void VelodyneCalibration::assignRings() {
  std::vector<std::size_t> order(lasers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return lasers[a].vertCorrection < lasers[b].vertCorrection;
  });
  for (std::size_t r = 0; r < order.size(); ++r) lasers[order[r]].ring = static_cast<int>(r);
}

Status VelodyneCalibration::validate() const {
  if (lasers.size() != 16 && lasers.size() != 32) {
    return Error::format("calibration has " + std::to_string(lasers.size()) +
                         " lasers; 16 or 32 are supported");
  }
  for (std::size_t i = 0; i < lasers.size(); ++i) {
    if (lasers[i].laserId != static_cast<int>(i)) {
      return Error::format("calibration laser ids are not 0.." +
                           std::to_string(lasers.size() - 1) + " in order");
    }
  }
  if (!(distanceResolution > 0.0 && distanceResolution < 1.0)) {
    return Error::format("calibration distance_resolution must be in (0, 1) m");
  }
  return {};
}

VelodyneCalibration VelodyneCalibration::vlp16() {
  static const double kElev[16] = {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15};
  return fromTable(kElev, nullptr, 16);
}

VelodyneCalibration VelodyneCalibration::hdl32e() {
  static const double kElev[32] = {
      -30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33, -25.33, -4.00, -24.00,
      -2.67,  -22.67, -1.33, -21.33, 0.00,  -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,
      -16.00, 5.33,  -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};
  return fromTable(kElev, nullptr, 32);
}

VelodyneCalibration VelodyneCalibration::vlp32c() {
  static const double kElev[32] = {
      -25,    -1,     -1.667, -15.639, -11.31, 0,     -0.667, -8.843, -7.254, 0.333, -0.333,
      -6.148, -5.333, 1.333,  0.667,   -4,     -4.667, 1.667, 1,      -3.667, -3.333, 3.333,
      2.333,  -2.667, -3,     7,       4.667,  -2.333, -2,    15,     10.333, -1.333};
  static const double kAzim[32] = {1.4, -4.2, 1.4, -1.4, 1.4, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4,
                                   -1.4, 4.2, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4, -4.2, 4.2, -1.4,
                                   1.4, -1.4, 1.4, -1.4, 1.4, -4.2, 4.2, -1.4, 1.4, -1.4};
  return fromTable(kElev, kAzim, 32);
}

Result<VelodyneCalibration> parseVelodyneCalibration(const std::string& yamlText,
                                                     const std::string& name) {
  VelodyneCalibration c;
  std::map<std::string, double> current;
  bool inLasers = false, haveLaser = false;
  double numLasers = -1;
  auto flush = [&]() {
    if (haveLaser) c.lasers.push_back(toLaser(current));
    current.clear();
    haveLaser = false;
  };
  std::stringstream in(yamlText);
  std::string raw;
  int lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line = raw.substr(0, raw.find('#'));
    if (trim(line).empty()) continue;
    const bool topLevel = line[0] != ' ' && line[0] != '-' && line[0] != '\t';
    if (topLevel) {
      flush();
      const std::string t = trim(line);
      inLasers = t.rfind("lasers:", 0) == 0;
      if (inLasers) continue;
      std::map<std::string, double> kv;
      if (!parsePairs(t, kv)) continue;  // keys we do not use may hold text
      if (kv.count("num_lasers")) numLasers = kv["num_lasers"];
      if (kv.count("distance_resolution")) c.distanceResolution = kv["distance_resolution"];
      continue;
    }
    if (!inLasers) continue;
    std::string t = trim(line);
    if (t[0] == '-') {
      flush();
      haveLaser = true;
      t = t.substr(1);
    }
    t.erase(std::remove(t.begin(), t.end(), '{'), t.end());
    t.erase(std::remove(t.begin(), t.end(), '}'), t.end());
    if (!parsePairs(t, current)) {
      return Error::format(name + ": line " + std::to_string(lineNo) +
                           " is not a list of 'key: number' pairs");
    }
  }
  flush();
  std::sort(c.lasers.begin(), c.lasers.end(),
            [](const LaserCorrection& a, const LaserCorrection& b) { return a.laserId < b.laserId; });
  if (numLasers >= 0 && static_cast<std::size_t>(numLasers) != c.lasers.size()) {
    return Error::format(name + ": num_lasers is " + std::to_string(int(numLasers)) +
                         " but " + std::to_string(c.lasers.size()) + " lasers are listed");
  }
  if (Status s = c.validate(); !s) return Error::format(name + ": " + s.error().message);
  c.assignRings();
  return c;
}

Result<VelodyneCalibration> loadVelodyneCalibration(const std::string& path) {
  const auto text = readTextFile(path);
  if (!text) return Error::io(path + ": cannot open the calibration file");
  return parseVelodyneCalibration(*text, path);
}

}  // namespace traverse::sensors
