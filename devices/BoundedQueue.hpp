#pragma once
// A bounded FIFO between a device's receiving thread and the recorder's writing thread.
// push() never blocks the receiver: when the queue is full the item is dropped and counted,
// so a slow disk shows up as a counted drop, never as a stalled socket (whose kernel buffer
// would then overflow silently). Thread-safe for one or more producers and consumers.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

namespace traverse::devices {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {}

  // False (and one more drop counted) when full.
  bool push(T item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (items_.size() >= capacity_) {
        ++drops_;
        return false;
      }
      items_.push_back(std::move(item));
      if (items_.size() > highWater_) highWater_ = items_.size();
    }
    ready_.notify_one();
    return true;
  }

  // The oldest item, or nullopt after `timeout` without one.
  std::optional<T> pop(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !items_.empty(); })) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    return item;
  }

  std::size_t drops() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return drops_;
  }
  std::size_t highWater() const {  // most items held at once
    std::lock_guard<std::mutex> lock(mutex_);
    return highWater_;
  }
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<T> items_;
  std::size_t drops_ = 0;
  std::size_t highWater_ = 0;
};

}  // namespace traverse::devices
