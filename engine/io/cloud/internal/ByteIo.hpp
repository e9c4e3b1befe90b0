#pragma once
// Byte-level input and output for the cloud readers and writers (private to io/cloud).
//
// Input reads a file through a 1 MB buffer, or a memory buffer (the fuzz entry point), with
// the same interface; every read reports how much it really got so that a reader can name
// where a truncated file ends. Output writes `path.part` and renames it onto `path` only in
// commit(), so a failed or cancelled write never leaves a half file under the final name.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::cloudio {

class Input {
 public:
  static Result<std::unique_ptr<Input>> openFile(const std::string& path);
  static std::unique_ptr<Input> fromMemory(const std::uint8_t* data, std::size_t size,
                                           std::string name);
  ~Input();
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  const std::string& name() const { return name_; }  // file name for messages
  std::uint64_t size() const { return size_; }
  std::uint64_t tell() const { return pos_; }
  bool seek(std::uint64_t pos);
  // Copies up to n bytes; returns how many were available.
  std::size_t read(void* dst, std::size_t n);
  // Reads through the next '\n' (dropping "\r\n"/"\n"); false at end of input.
  bool readLine(std::string& line);
  bool atEnd() const { return pos_ >= size_; }

 private:
  Input() = default;
  bool fill();  // refills the buffer at pos_; false at end

  std::string name_;
  std::FILE* file_ = nullptr;
  const std::uint8_t* mem_ = nullptr;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  std::vector<std::uint8_t> buf_;
  std::uint64_t bufStart_ = 0;  // file offset of buf_[0]
  std::size_t bufLen_ = 0;
};

class Output {
 public:
  static Result<std::unique_ptr<Output>> create(const std::string& path);
  ~Output();  // removes the .part file unless commit() succeeded
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  void write(const void* data, std::size_t n);
  void put(const std::string& s) { write(s.data(), s.size()); }
  template <class T>
  void putLe(T v) {  // little-endian scalar
    write(&v, sizeof(T));
  }
  std::uint64_t tell() const { return written_; }
  // Overwrites bytes already written at `pos` (header patches); keeps the write position.
  void patch(std::uint64_t pos, const void* data, std::size_t n);
  Status status() const;  // the first write failure, if any
  Status commit();        // flush, close, rename path.part -> path
  const std::string& path() const { return path_; }

 private:
  Output() = default;
  void flushBuffer();

  std::string path_, partPath_;
  std::FILE* file_ = nullptr;
  std::vector<char> buf_;
  std::uint64_t written_ = 0;
  bool failed_ = false;
  bool committed_ = false;
};

// The file name without folders, for messages ("scan.ply: ...").
std::string baseName(const std::string& path);

}  // namespace traverse::cloudio
