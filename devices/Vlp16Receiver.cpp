#include "devices/Vlp16Receiver.hpp"

#include <array>
#include <chrono>

namespace traverse::devices {

Result<std::unique_ptr<Vlp16Receiver>> Vlp16Receiver::open(const Vlp16ReceiverSettings& s) {
  auto data = UdpReceiver::bind(s.data, s.receiveBuffer);
  if (!data) return data.error();
  std::unique_ptr<UdpReceiver> position;
  if (s.positionPort >= 0) {
    Endpoint at = s.data;
    at.port = static_cast<std::uint16_t>(s.positionPort);
    auto p = UdpReceiver::bind(at, 1 << 20);
    if (!p) return p.error();
    position = std::make_unique<UdpReceiver>(std::move(*p));
  }
  return std::unique_ptr<Vlp16Receiver>(
      new Vlp16Receiver(std::move(*data), std::move(position), s.queueCapacity));
}

Vlp16Receiver::Vlp16Receiver(UdpReceiver data, std::unique_ptr<UdpReceiver> position,
                             std::size_t capacity)
    : data_(std::move(data)), position_(std::move(position)), queue_(capacity) {}

Vlp16Receiver::~Vlp16Receiver() { stop(); }

void Vlp16Receiver::start() {
  if (running_.exchange(true)) return;
  threads_.emplace_back([this] { loop(data_, false); });
  if (position_) threads_.emplace_back([this] { loop(*position_, true); });
}

void Vlp16Receiver::stop() {
  running_ = false;
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void Vlp16Receiver::loop(UdpReceiver& socket, bool position) {
  std::array<std::uint8_t, 1500> buffer{};
  while (running_) {
    auto d = socket.receive(buffer.data(), buffer.size(), 50);
    if (!d) {  // a failing socket: count it and keep trying while the session runs
      ++errors_;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (d->arrival == 0.0) continue;  // timeout
    Vlp16Datagram item;
    item.position = position;
    item.truncated = d->truncated;
    item.arrival = d->arrival;
    item.kernelDrops = d->kernelDrops;
    const std::size_t n = std::min(d->size, buffer.size());
    item.bytes.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(n));
    queue_.push(std::move(item));
  }
}

}  // namespace traverse::devices
