#include "devices/recorder/SessionBag.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>

#include "io/messages/RosSerialization.hpp"

namespace traverse::devices {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

std::string clockText(double t) {
  const auto secs = static_cast<std::time_t>(std::floor(t));
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char text[32];
  std::snprintf(text, sizeof text, "%02d:%02d:%06.3f UTC", tm.tm_hour, tm.tm_min,
                tm.tm_sec + (t - std::floor(t)));
  return text;
}

SessionBag::SessionBag(std::optional<BagWriter> bag, const RecorderSettings& settings)
    : bag_(std::move(bag)), settings_(settings) {
  const auto& text = ros::stringTypeInfo();
  eventConn_ = addConnection("/traverse/events", text.type, text.md5sum, text.definition);
}

std::uint32_t SessionBag::addConnection(const std::string& topic, const std::string& type,
                                        const std::string& md5sum, const std::string& definition) {
  const auto id = bag_ ? bag_->addConnection(topic, type, md5sum, definition, "/traverse_record")
                      : static_cast<std::uint32_t>(topics_.size());
  if (topics_.size() <= id) topics_.resize(id + 1);
  topics_[id] = topic;
  return id;
}

void SessionBag::tap(std::uint32_t connection, double time, const std::vector<std::uint8_t>& data) {
  if (settings_.onMessage && connection < topics_.size()) {
    settings_.onMessage(topics_[connection], time, data);
  }
}

Status SessionBag::write(std::uint32_t connection, double time,
                         const std::vector<std::uint8_t>& data) {
  tap(connection, time, data);
  if (!bag_) return {};
  if (pausedAt(time)) {
    ++report_.pausedMessages;
    return {};
  }
  return bag_->write(connection, msg::Time::fromSec(time), data);
}

bool SessionBag::pause(double time) {
  std::lock_guard<std::mutex> lock(pauseMutex_);
  if (!paused_.empty() && paused_.back().second == 0.0) return false;
  paused_.emplace_back(time, 0.0);
  return true;
}

bool SessionBag::resume(double time) {
  std::lock_guard<std::mutex> lock(pauseMutex_);
  if (paused_.empty() || paused_.back().second != 0.0) return false;
  paused_.back().second = std::max(time, paused_.back().first);
  return true;
}

bool SessionBag::pausedAt(double time) const {
  std::lock_guard<std::mutex> lock(pauseMutex_);
  for (const auto& [from, to] : paused_) {
    if (time >= from && (to == 0.0 || time <= to)) return true;
  }
  return false;
}

double SessionBag::pausedSeconds() const {
  std::lock_guard<std::mutex> lock(pauseMutex_);
  double total = 0.0;
  for (const auto& [from, to] : paused_) total += to == 0.0 ? 0.0 : to - from;
  return total;
}

Status SessionBag::event(const json& e, double time) {
  json out = e;
  out["t"] = time;
  ++report_.events;
  const std::string text = out.dump();
  if (settings_.onEvent) settings_.onEvent(text);
  return bag_ ? bag_->write(eventConn_, msg::Time::fromSec(time), ros::encodeString(text)) : Status{};
}

Status SessionBag::connected(const DeviceWatch& w, nlohmann::json details, double arrival) {
  details["device"] = w.name;
  details["event"] = "connected";
  return event(details, arrival);
}

Status SessionBag::countGrew(std::size_t total, std::size_t& seen, nlohmann::json e) {
  if (total <= seen) return {};
  e["count"] = total - seen;
  e["total"] = total;
  seen = total;
  return event(e, wallNow());
}

Status SessionBag::alive(DeviceWatch& w, double arrival) {
  w.connected = true;
  if (w.silent) {
    w.silent = false;
    for (auto it = report_.gaps.rbegin(); it != report_.gaps.rend(); ++it) {
      if (it->device == w.name && it->end == 0.0) {
        it->end = arrival;
        const double gap = arrival - it->start;
        TRAVERSE_TRY(event({{"device", w.name},
                            {"event", "reconnected"},
                            {"gap_start", it->start},
                            {"gap_end", arrival},
                            {"gap_s", gap}},
                           arrival));
        char text[64];
        std::snprintf(text, sizeof text, "%.2f", gap);
        progress_->warn(w.name + ": data again at " + clockText(arrival) + " after a gap of " +
                        text + " s");
        break;
      }
    }
  }
  w.last = Clock::now();
  w.lastArrival = arrival;
  return {};
}

Result<bool> SessionBag::silence(DeviceWatch& w) {
  if (!w.connected || w.silent ||
      std::chrono::duration<double>(Clock::now() - w.last).count() <= settings_.silenceSeconds) {
    return false;
  }
  w.silent = true;
  report_.gaps.push_back({w.name, w.lastArrival, 0.0});
  const double now = wallNow();
  TRAVERSE_TRY(event(
      {{"device", w.name}, {"event", "silent"}, {"gap_start", w.lastArrival}, {"detected_at", now}},
      now));
  progress_->warn(w.name + ": no data since " + clockText(w.lastArrival));
  return true;
}

}  // namespace traverse::devices
