#pragma once
// Private: little-endian ROS1 wire reader/writer used by RosSerialization.cpp and the bag
// code. The reader never reads past `end`; after the first short read it stays failed and
// returns zeros, so decoders check ok() once at the end.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace traverse::wire {

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), begin_(data), end_(data + size) {}

  bool ok() const { return ok_; }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  bool atEnd() const { return p_ == end_; }

  template <class T>
  T pod() {
    T v{};
    if (!take(sizeof(T))) return v;
    std::memcpy(&v, p_ - sizeof(T), sizeof(T));
    return v;
  }
  std::uint8_t u8() { return pod<std::uint8_t>(); }
  std::uint32_t u32() { return pod<std::uint32_t>(); }
  std::uint64_t u64() { return pod<std::uint64_t>(); }
  float f32() { return pod<float>(); }
  double f64() { return pod<double>(); }

  std::string string() {
    const std::uint32_t n = u32();
    if (!take(n)) return {};
    return std::string(reinterpret_cast<const char*>(p_ - n), n);
  }
  // Fills `out` with `n` elements of trivially copyable T (n bounded by the bytes left).
  template <class T>
  void podArray(std::vector<T>& out, std::size_t n) {
    if (n > remaining() / sizeof(T)) {
      ok_ = false;
      p_ = end_;
      return;
    }
    out.resize(n);
    if (n != 0) std::memcpy(out.data(), p_, n * sizeof(T));
    p_ += n * sizeof(T);
  }
  template <class T>
  std::vector<T> podVector() {
    std::vector<T> v;
    podArray(v, u32());
    return v;
  }
  template <class T, std::size_t N>
  void fixed(T (&out)[N]) {
    for (auto& x : out) x = pod<T>();
  }
  bool take(std::size_t n) {
    if (!ok_ || n > remaining()) {
      ok_ = false;
      p_ = end_;
      return false;
    }
    p_ += n;
    return true;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* begin_;
  const std::uint8_t* end_;
  bool ok_ = true;
};

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}

  template <class T>
  void pod(T v) {
    const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
    out_.insert(out_.end(), b, b + sizeof(T));
  }
  void u8(std::uint8_t v) { pod(v); }
  void u32(std::uint32_t v) { pod(v); }
  void u64(std::uint64_t v) { pod(v); }
  void f32(float v) { pod(v); }
  void f64(double v) { pod(v); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  template <class T>
  void podVector(const std::vector<T>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }

 private:
  std::vector<std::uint8_t>& out_;
};

}  // namespace traverse::wire
