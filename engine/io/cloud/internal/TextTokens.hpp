#pragma once
// Whitespace-separated tokens across lines (ASCII PLY and PCD bodies).
#include <string>

#include "io/cloud/internal/ByteIo.hpp"
#include "io/cloud/internal/Fields.hpp"

namespace traverse::cloudio {

class TextTokens {
 public:
  explicit TextTokens(Input& in) : in_(in) {}
  // The next token as a number; false at the end of input or when it is not a number
  // (atEnd() tells which).
  bool nextNumber(double& out) {
    const char* b = nullptr;
    const char* e = nullptr;
    if (!next(b, e)) return false;
    return parseNumber(b, e, out);
  }
  bool skip() {
    const char* b = nullptr;
    const char* e = nullptr;
    return next(b, e);
  }
  bool atEnd() const { return end_; }
  long lineNumber() const { return lineNo_; }

  // Whole-line access for line-oriented bodies (PCD ascii): the next non-empty line.
  bool nextLine(std::string& line) {
    while (in_.readLine(line)) {
      ++lineNo_;
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    end_ = true;
    return false;
  }

 private:
  bool next(const char*& b, const char*& e) {
    for (;;) {
      while (pos_ < line_.size() && isSpace(line_[pos_])) ++pos_;
      if (pos_ < line_.size()) break;
      if (!in_.readLine(line_)) {
        end_ = true;
        return false;
      }
      ++lineNo_;
      pos_ = 0;
    }
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !isSpace(line_[pos_])) ++pos_;
    b = line_.data() + start;
    e = line_.data() + pos_;
    return true;
  }
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

  Input& in_;
  std::string line_;
  std::size_t pos_ = 0;
  long lineNo_ = 0;
  bool end_ = false;
};

}  // namespace traverse::cloudio
