#pragma once
// Decoder of Hatanaka's Compact RINEX (CRINEX 1.0 for RINEX 2.xx, CRINEX 3.0 for RINEX 3.xx;
// Y. Hatanaka, "A Compression Format and Tools for GNSS Observation Data", Bulletin of the
// Geographical Survey Institute 55, 2008, section 3, and the crinex.doc of RNXCMP) into the
// RINEX observation text it was made from, one line at a time (constant memory).
//
// What it undoes:
// - the two CRINEX header lines (CRINEX VERS / TYPE, CRINEX PROG / DATE) before the RINEX header,
//   which is copied as it is;
// - the epoch line, differenced as text against the previous epoch line (a blank keeps the old
//   character, '&' makes it a blank, any other character replaces it) and holding all satellites
//   on one line; a line starting with '&' (CRINEX 1) or '>' (CRINEX 3) is complete. It is written
//   back with the satellites wrapped 12 per line (RINEX 2) and the receiver clock offset placed;
// - event records (epoch flag 2-5): their special records are copied;
// - the receiver clock offset line and each satellite's observables: integers (the value times
//   1000, the clock times 1e9 (RINEX 2) or 1e12 (RINEX 3)) differenced to an order given by "n&"
//   where a field (re)starts, the last n values kept per satellite and observable; an empty field is
//   a blank observation, and a field after a blank restarts with "n&";
// - the LLI/SSI flags of a satellite, one text line differenced like the epoch line.
// Bad input (a broken header, a field that is not an integer, a difference before its "n&",
// fewer data lines than the epoch announces, a satellite of a system without observation types)
// throws slipguard::Error with the name and the CRINEX line.
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace slipguard::gnss {

class CompactRinexDecoder {
 public:
  /// Reads the CRINEX header lines from `in` (which must outlive the decoder); throws
  /// slipguard::Error if they are not there.
  CompactRinexDecoder(std::istream& in, std::string name);

  /// True if `firstLine` is the first line of a Compact RINEX file.
  static bool isCompactRinex(const std::string& firstLine);

  /// The next line of RINEX text (without its newline); false at the end of the input.
  bool nextLine(std::string& line);

  /// Line number of the last CRINEX line read (1-based).
  long lineNumber() const { return lineNumber_; }

 private:
  // One observable of one satellite: its last value and differences, up to its order.
  struct Differences {
    int order = -1;                // -1: no value (blank, or never started)
    int count = 0;                 // values seen since the "n&" (caps at order)
    std::vector<std::int64_t> d;   // d[0]: the last value, d[k]: its k-th difference
  };
  struct SatelliteState {
    std::vector<Differences> values;
    std::string flags;
  };

  bool readLine(std::string& line);
  [[noreturn]] void fail(const std::string& message) const;
  void readHeader();
  void decodeEpoch(const std::string& epochDiff);
  void decodeSatellite(const std::string& sat, const std::string& line, std::vector<std::string>& fields,
                       std::string& flags);
  bool decodeValue(const std::string& field, Differences& state, std::int64_t& value) const;
  void writeEpoch2(const std::string& epoch, int count, const std::string& clock,
                   const std::vector<std::string>& sats);
  void writeEpoch3(const std::string& epoch, const std::string& clock);
  static std::string formatFixed(std::int64_t value, int decimals, int width);

  std::istream& in_;
  std::string name_;
  long lineNumber_ = 0;
  bool version3_ = false;
  std::map<char, int> typeCount_;  // observables per system ('*': RINEX 2, all systems)
  std::string epochLine_;          // the last epoch line, decoded (CRINEX layout)
  Differences clock_;
  std::map<std::string, SatelliteState> satellites_;
  std::deque<std::string> out_;
};

}  // namespace slipguard::gnss
