#include "io/bag/ByteSource.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace traverse::bag {
namespace {

class FileSource final : public ByteSource {
 public:
  FileSource(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;

  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t pos, void* dst, std::size_t n) const override {
    if (pos > size_ || n > size_ - pos) return false;
    auto* out = static_cast<char*>(dst);
    while (n > 0) {
      const ssize_t got = ::pread(fd_, out, n, static_cast<off_t>(pos));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      out += got;
      pos += static_cast<std::uint64_t>(got);
      n -= static_cast<std::size_t>(got);
    }
    return true;
  }

 private:
  int fd_;
  std::uint64_t size_;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::vector<std::uint8_t> owned, const std::uint8_t* p, std::size_t n)
      : owned_(std::move(owned)), p_(owned_.empty() ? p : owned_.data()),
        n_(owned_.empty() ? n : owned_.size()) {}
  std::uint64_t size() const override { return n_; }
  bool read(std::uint64_t pos, void* dst, std::size_t n) const override {
    if (pos > n_ || n > n_ - pos) return false;
    if (n != 0) std::memcpy(dst, p_ + pos, n);
    return true;
  }
  const std::uint8_t* data() const override { return p_; }

 private:
  std::vector<std::uint8_t> owned_;
  const std::uint8_t* p_;
  std::size_t n_;
};

}  // namespace

Result<std::shared_ptr<ByteSource>> openFileSource(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error::io(path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return Error::io(path + ": is not a regular file");
  }
  return std::shared_ptr<ByteSource>(
      std::make_shared<FileSource>(fd, static_cast<std::uint64_t>(st.st_size)));
}

std::shared_ptr<ByteSource> memorySource(std::vector<std::uint8_t> bytes) {
  return std::make_shared<MemorySource>(std::move(bytes), nullptr, 0);
}

std::shared_ptr<ByteSource> memoryView(const std::uint8_t* data, std::size_t size) {
  return std::make_shared<MemorySource>(std::vector<std::uint8_t>{}, data, size);
}

}  // namespace traverse::bag
