#include "devices/RigFile.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/AtomicFile.hpp"

namespace traverse::devices {
namespace {

using nlohmann::json;

// The file as JSON; nullopt when it does not exist.
Result<std::optional<json>> readJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::optional<json>();
  std::stringstream text;
  text << in.rdbuf();
  json j = json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Error::format(path + " is not a rig file (not a JSON object)");
  }
  return std::optional<json>(std::move(j));
}

Result<std::string> textOf(const json& devices, const char* key, const std::string& path) {
  const auto& v = devices.at(key);
  if (!v.is_string()) return Error::format(path + ": devices." + key + " is not a string");
  return v.get<std::string>();
}

Status readWebcams(const json& list, RecorderSettings& s, const std::string& path) {
  if (!list.is_array()) return Error::format(path + ": devices.webcams is not a list");
  for (const auto& w : list) {
    if (!w.is_object() || !w.contains("source") || !w["source"].is_string()) {
      return Error::format(path + ": each of devices.webcams needs a \"source\" string");
    }
    WebcamInput in{w["source"].get<std::string>(), defaultWebcamName(s.webcams.size())};
    if (w.contains("name") && w["name"].is_string()) in.name = w["name"].get<std::string>();
    if (!isWebcamName(in.name)) {
      return Error::format(path + ": the webcam name '" + in.name +
                           "' is not a letter followed by letters, digits and _");
    }
    s.webcams.push_back(in);
  }
  return {};
}

}  // namespace

Result<RecorderSettings> readRigDevices(const std::string& path) {
  auto file = readJson(path);
  if (!file) return file.error();
  if (!*file) return Error::io("cannot read the rig file " + path);
  const json& j = **file;
  if (!j.contains("devices") || !j["devices"].is_object()) {
    return Error::format(path + " names no devices (no \"devices\" object)");
  }
  const json& d = j["devices"];
  RecorderSettings s;
  s.monitorOnly = true;
  for (const auto& [key, port] :
       {std::pair<const char*, std::uint16_t>{"vlp16", 2368}, {"hokuyo", 10940}}) {
    if (!d.contains(key)) continue;
    auto text = textOf(d, key, path);
    if (!text) return text.error();
    auto e = parseEndpoint(*text, port);
    if (!e) return Error::format(path + ": devices." + key + ": " + e.error().message);
    (std::string(key) == "vlp16" ? s.vlp16 : s.hokuyo) = *e;
  }
  if (d.contains("vlp16PositionPort")) {
    const auto& p = d["vlp16PositionPort"];
    if (!p.is_number_integer() || p.get<int>() < -1 || p.get<int>() > 65535) {
      return Error::format(path + ": devices.vlp16PositionPort is 0 to 65535, or -1 for none");
    }
    s.vlp16PositionPort = p.get<int>();
  }
  for (const auto& [key, field] :
       {std::pair<const char*, std::string*>{"rplidar", &s.rplidar}, {"pantilt", &s.pantilt}}) {
    if (!d.contains(key)) continue;
    auto text = textOf(d, key, path);
    if (!text) return text.error();
    *field = *text;
  }
  if (d.contains("rplidarMode")) {
    auto mode = textOf(d, "rplidarMode", path);
    if (!mode) return mode.error();
    if (*mode != "scan" && *mode != "express") {
      return Error::format(path + ": devices.rplidarMode is scan or express, not '" + *mode + "'");
    }
    s.rplidarExpress = *mode == "express";
  }
  if (d.contains("webcams")) TRAVERSE_TRY(readWebcams(d["webcams"], s, path));
  if (!s.vlp16 && !s.hokuyo && s.rplidar.empty() && s.pantilt.empty() && s.webcams.empty()) {
    return Error::format(path + " names no devices (its \"devices\" object is empty)");
  }
  return s;
}

Status writeRigDevices(const std::string& path, const RecorderSettings& s) {
  auto file = readJson(path);
  if (!file) return file.error();
  json j = *file ? **file : json::object();
  json d = json::object();
  if (s.vlp16) {
    d["vlp16"] = s.vlp16->text();
    d["vlp16PositionPort"] = s.vlp16PositionPort;
  }
  if (s.hokuyo) d["hokuyo"] = s.hokuyo->text();
  if (!s.rplidar.empty()) {
    d["rplidar"] = s.rplidar;
    d["rplidarMode"] = s.rplidarExpress ? "express" : "scan";
  }
  if (!s.pantilt.empty()) d["pantilt"] = s.pantilt;
  if (!s.webcams.empty()) {
    json cams = json::array();
    for (const auto& w : s.webcams) cams.push_back({{"source", w.source}, {"name", w.name}});
    d["webcams"] = cams;
  }
  j["devices"] = d;
  return writeFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace traverse::devices
