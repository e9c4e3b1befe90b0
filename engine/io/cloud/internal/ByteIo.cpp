#include "io/cloud/internal/ByteIo.hpp"

#include <algorithm>
#include <cerrno>
#include <filesystem>

namespace traverse::cloudio {
namespace {
constexpr std::size_t kBufferSize = 1 << 20;
}

std::string baseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

Result<std::unique_ptr<Input>> Input::openFile(const std::string& path) {
  std::unique_ptr<Input> in(new Input());
  in->name_ = baseName(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Error::io(path + ": is a folder, not a point-cloud file");
  }
  in->file_ = std::fopen(path.c_str(), "rb");
  if (!in->file_) return Error::io(path + ": cannot open (" + std::strerror(errno) + ")");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return Error::io(path + ": cannot read its size (" + ec.message() + ")");
  in->size_ = size;
  in->buf_.resize(kBufferSize);
  return in;
}

std::unique_ptr<Input> Input::fromMemory(const std::uint8_t* data, std::size_t size,
                                         std::string name) {
  std::unique_ptr<Input> in(new Input());
  in->name_ = std::move(name);
  in->mem_ = data;
  in->size_ = size;
  return in;
}

Input::~Input() {
  if (file_) std::fclose(file_);
}

bool Input::seek(std::uint64_t pos) {
  if (pos > size_) return false;
  pos_ = pos;
  return true;
}

bool Input::fill() {
  if (pos_ >= size_) return false;
  if (pos_ >= bufStart_ && pos_ < bufStart_ + bufLen_) return true;
  if (std::fseek(file_, static_cast<long>(pos_), SEEK_SET) != 0) return false;
  bufStart_ = pos_;
  bufLen_ = std::fread(buf_.data(), 1, buf_.size(), file_);
  return bufLen_ > 0;
}

std::size_t Input::read(void* dst, std::size_t n) {
  auto* out = static_cast<std::uint8_t*>(dst);
  const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - std::min(size_, pos_)));
  if (mem_ || !file_) {
    if (want) std::memcpy(out, mem_ + pos_, want);
    pos_ += want;
    return want;
  }
  std::size_t got = 0;
  if (want >= kBufferSize) {  // large reads bypass the buffer
    if (std::fseek(file_, static_cast<long>(pos_), SEEK_SET) != 0) return 0;
    got = std::fread(out, 1, want, file_);
    pos_ += got;
    return got;
  }
  while (got < want && fill()) {
    const std::size_t at = static_cast<std::size_t>(pos_ - bufStart_);
    const std::size_t k = std::min(want - got, bufLen_ - at);
    std::memcpy(out + got, buf_.data() + at, k);
    got += k;
    pos_ += k;
  }
  return got;
}

bool Input::readLine(std::string& line) {
  line.clear();
  if (pos_ >= size_) return false;
  while (pos_ < size_) {
    const std::uint8_t* base = nullptr;
    std::size_t avail = 0;
    if (mem_ || !file_) {
      base = mem_ + pos_;
      avail = static_cast<std::size_t>(size_ - pos_);
    } else {
      if (!fill()) break;
      const std::size_t at = static_cast<std::size_t>(pos_ - bufStart_);
      base = buf_.data() + at;
      avail = bufLen_ - at;
    }
    const void* nl = std::memchr(base, '\n', avail);
    const std::size_t k = nl ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(nl) - base) : avail;
    line.append(reinterpret_cast<const char*>(base), k);
    pos_ += k;
    if (nl) {
      ++pos_;
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

Result<std::unique_ptr<Output>> Output::create(const std::string& path) {
  std::unique_ptr<Output> out(new Output());
  out->path_ = path;
  out->partPath_ = path + ".part";
  out->file_ = std::fopen(out->partPath_.c_str(), "wb");
  if (!out->file_) {
    return Error::io(path + ": cannot create (" + std::strerror(errno) + ")");
  }
  out->buf_.reserve(kBufferSize);
  return out;
}

Output::~Output() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(partPath_, ec);
  }
}

void Output::flushBuffer() {
  if (buf_.empty() || failed_) {
    buf_.clear();
    return;
  }
  if (std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size()) failed_ = true;
  buf_.clear();
}

void Output::write(const void* data, std::size_t n) {
  if (failed_) return;
  if (buf_.size() + n > kBufferSize) flushBuffer();
  const char* p = static_cast<const char*>(data);
  if (n >= kBufferSize) {
    if (std::fwrite(p, 1, n, file_) != n) failed_ = true;
  } else {
    buf_.insert(buf_.end(), p, p + n);
  }
  written_ += n;
}

void Output::patch(std::uint64_t pos, const void* data, std::size_t n) {
  flushBuffer();
  if (failed_) return;
  if (std::fseek(file_, static_cast<long>(pos), SEEK_SET) != 0 ||
      std::fwrite(data, 1, n, file_) != n ||
      std::fseek(file_, 0, SEEK_END) != 0) {
    failed_ = true;
  }
}

Status Output::status() const {
  if (failed_) return Error::io(path_ + ": write failed (disk full or removed?)");
  return {};
}

Status Output::commit() {
  flushBuffer();
  if (!failed_ && std::fflush(file_) != 0) failed_ = true;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  TRAVERSE_TRY(status());
  std::error_code ec;
  std::filesystem::rename(partPath_, path_, ec);
  if (ec) return Error::io(path_ + ": cannot rename the finished file into place (" + ec.message() + ")");
  committed_ = true;
  return {};
}

}  // namespace traverse::cloudio
