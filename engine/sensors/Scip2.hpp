#pragma once
// Hokuyo SCIP 2.0 (UTM-30LX, URG-04LX; "Communication Protocol Specification SCIP 2.0"):
// the sensor-to-host byte stream cut into replies and decoded. Pure code: bytes in, replies
// out, no I/O, so a live TCP/serial stream and a recorded one go through the same code.
//
// A reply is the echoed command line, a status line (2 characters + checksum), payload
// lines each ending in a checksum character, and an empty line. A line's checksum is the
// sum of its bytes, & 0x3F, + 0x30; on `KEY:value;c` lines (VV/PP/II) the ';' is not summed.
// Data lines of MD/MS/GD/GS/ME carry values in 6-bit characters (value + 0x30), 2, 3 or 4
// characters per value, and may be split across lines of 64 characters.
//
// A reply with a bad checksum is kept (so the caller can count it) with checksumOk false;
// decodeScan() refuses it, so the scan is dropped, never half used. Garbage between
// replies is skipped up to the next line. Deterministic; a parser is not thread-safe.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/Result.hpp"

namespace traverse::sensors {

struct ScipReply {
  std::string echo;                // the command as echoed ("GD0044072501", "MD...", "VV")
  std::string status;              // two characters: "00" ok, "99" MD/MS data, "0x" errors
  std::vector<std::string> lines;  // payload lines without their checksum character
  bool checksumOk = true;          // every line's checksum (status and payload) matched
  std::size_t badLines = 0;
};

class ScipParser {
 public:
  // Bounds a reply; a reply longer than this (no empty line: garbage) is dropped.
  explicit ScipParser(std::size_t maxReplyBytes = 1 << 16) : maxReplyBytes_(maxReplyBytes) {}

  // Appends bytes; returns the replies they completed.
  std::vector<ScipReply> feed(const std::uint8_t* data, std::size_t size);

  std::size_t checksumErrors() const { return checksumErrors_; }  // replies with a bad line
  std::size_t droppedBytes() const { return droppedBytes_; }      // overlong replies

 private:
  std::size_t maxReplyBytes_;
  std::string line_;
  std::vector<std::string> pending_;  // lines of the reply being read
  std::size_t pendingBytes_ = 0;
  std::size_t checksumErrors_ = 0, droppedBytes_ = 0;
};

// The SCIP checksum character of `text`.
char scipChecksum(const std::string& text);
// A line as the sensor sends it: text + checksum (KEY:value lines: "KEY:value;c").
std::string scipLine(const std::string& text, bool keyValue = false);
// N-character encoding of `value` (2, 3 or 4 characters, 6 bits each).
std::string scipEncode(std::uint32_t value, int characters);
// Decodes `characters` characters at text[at...]; false on a character outside 0x30..0x6F.
bool scipDecode(const std::string& text, std::size_t at, int characters, std::uint32_t& value);

// VV, PP, II: the KEY:value pairs.
Result<std::map<std::string, std::string>> scipKeyValues(const ScipReply& reply);

struct ScipScan {
  char command = 'G';          // 'G' (GD/GS), 'M' (MD/MS), 'E' (ME: with intensities)
  int startStep = 0, endStep = 0, cluster = 1;
  int scansLeft = 0;           // MD/MS/ME: the echo's remaining scans (0: endless)
  std::uint32_t timestamp = 0; // [ms] the sensor's 24-bit counter
  std::vector<std::uint32_t> ranges;       // [mm]; values < 20 (UTM: < 23) are error codes
  std::vector<std::uint32_t> intensities;  // ME only
};

// GD/GS/MD/MS/ME data replies (status "00" for GD/GS, "99" for MD/MS/ME data).
// Format error for a bad checksum, a wrong count of values or an echo that is no scan.
Result<ScipScan> decodeScan(const ScipReply& reply);

// TM1: the sensor's time [ms] (24 bits).
Result<std::uint32_t> decodeTime(const ScipReply& reply);

}  // namespace traverse::sensors
