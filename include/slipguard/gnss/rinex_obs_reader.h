#pragma once
// Streaming reader of RINEX observation files, versions 2.10/2.11 and 3.02-3.05 (mixed G R E C
// J S). The header is read on construction; next() then returns one epoch at a time, so a file
// of any length is read in constant memory.
//
// What it keeps: every observation code under its RINEX 3 name (RINEX 2 codes mapped, see
// mapRinex2Codes), each value with its LLI and SSI; blank fields are left out of the epoch.
// Epoch flags (RINEX 3.04 table A3): 0 and 1 are returned; 2-5 are event records whose special
// records (header lines) are skipped; 6 lists cycle slips: the reader sets LLI bit 0 on the
// listed carrier phases of the epoch with the same time and does not return the record itself.
// BeiDou B1I codes of RINEX 3.00-3.02 files (band 1: C1I, L1I, ...) are renamed to the band 2
// of RINEX 3.03+ (C2I, L2I, ...), so one signal has one name whatever the file's version.
// Epoch times are converted to GPST from the file's time system (GPS, GAL, BDT, GLO).
//
// Bad input: a file that is empty, does not start with "RINEX VERSION / TYPE", is not an
// observation file, has no END OF HEADER, has no observation types or fewer than it announces,
// or a header field that does not parse throws slipguard::Error with file and line. A malformed epoch (garbled number or
// satellite id, a number cut short by the end of its line, fewer satellite lines than announced,
// an epoch cut by the end of the file, an epoch not later than the one before it: a repeated or
// backwards time) is skipped with a counted warning (WarningLog category "rinex_obs"), and reading goes on at the
// next epoch. An unknown observation type in the header is kept under its name with a warning.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/observation_source.h"
#include "slipguard/gnss/rinex_input.h"
#include "slipguard/gnss/types.h"

#include <fstream>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace slipguard::gnss {

class RinexObsReader : public ObservationSource {
 public:
  /// Opens `path` (plain, gzip, compress or Compact RINEX: see rinex_input.h) and reads its
  /// header; throws slipguard::Error if it cannot.
  /// Warnings go to `warnings` when given (it must outlive the reader), else to an own log.
  explicit RinexObsReader(const std::string& path, WarningLog* warnings = nullptr);
  /// Reads several files of one receiver (hourly or 15-minute pieces) as one: they are taken in
  /// the order of their first epochs, an epoch that is not after the one before (the same
  /// epoch at the edge of two files) is dropped with a counted warning, and header() is the
  /// first file's with the observation types of all of them. Throws slipguard::Error if the
  /// list is empty or the headers disagree on the marker, receiver, antenna or its offsets.
  explicit RinexObsReader(const std::vector<std::string>& paths, WarningLog* warnings = nullptr);
  /// Reads from a stream (tests, fuzzing); `name` is used in messages.
  RinexObsReader(std::istream& in, const std::string& name, WarningLog* warnings = nullptr);
  ~RinexObsReader() override;
  RinexObsReader(const RinexObsReader&) = delete;
  RinexObsReader& operator=(const RinexObsReader&) = delete;

  const ObservationHeader& header() const override { return header_; }
  /// The next observation epoch (flag 0 or 1); false at the end of the file.
  bool next(ObservationEpoch& epoch);
  Fetch fetch(ObservationEpoch& epoch, double) override { return next(epoch) ? Fetch::Epoch : Fetch::End; }

  const std::string& name() const override { return name_; }
  /// Line number of the last line read (1-based).
  long lineNumber() const { return lineNumber_; }
  WarningLog& warnings() { return *warnings_; }
  /// Number of epochs skipped as malformed so far.
  std::size_t skippedEpochs() const { return skippedEpochs_; }

 private:
  struct SlipMark {
    GpsTime time;
    SatId sat;
    std::string code;
  };
  enum class Record { Observations, Slips, End };

  void readHeader();
  void resetFileState();
  bool openNextFile();
  void joinHeader(const ObservationHeader& other, const std::string& otherName);
  void parseHeaderLine(const std::string& label);
  void finishHeader();
  bool readLine();
  void warnAt(const std::string& message, long line);
  Record readRecord(ObservationEpoch& epoch);
  Record readRecord3(ObservationEpoch& epoch);
  Record readRecord2(ObservationEpoch& epoch);
  // Pieces the RINEX 2 and 3 epoch readers share (see the .cpp).
  enum class EpochStart { Data, Skipped, End };
  bool isEpochLine() const;
  void skipToEpochLine();
  EpochStart readFlagAndCount(std::size_t flagColumn, std::size_t countColumn, long& flag, long& count);
  EpochStart nextDataEpochLine(std::size_t flagColumn, std::size_t countColumn, long& flag, long& count);
  bool parseEpochLineTime(std::size_t yearColumn, std::size_t yearWidth, std::size_t monthColumn,
                          std::size_t clockColumn, std::size_t clockWidth, ObservationEpoch& epoch) const;
  void skipEpoch(const std::string& problem, long epochLine);
  bool parseEpochTime(int year, int month, int day, int hour, int minute, double second, GpsTime& t) const;
  enum class Field { Value, Blank, Bad };
  Field parseObservationField(std::size_t start, ObservationValue& value) const;
  bool parseSatelliteValues2(const std::vector<std::string>& codes, std::size_t codeOffset, SatelliteObservation& sat);
  bool parseSatelliteValues3(const std::vector<std::string>& codes, const std::vector<std::size_t>& order,
                             SatelliteObservation& sat);
  bool looksLikeEpochLine2() const;
  void applySlips(ObservationEpoch& epoch);

  std::unique_ptr<RinexInput> input_;
  std::vector<std::string> nextFiles_;  // files still to read after this one, in time order
  bool joined_ = false;                 // reading the second or a later file of a list
  bool epochFromThisFile_ = false;      // an epoch of the current file has been returned
  std::istream* in_ = nullptr;
  std::string name_;
  WarningLog ownWarnings_;
  WarningLog* warnings_ = nullptr;
  ObservationHeader header_;
  bool rinex2_ = false;
  char timeSystem_ = 'G';  // G (GPS, also GAL, QZS, IRN), C (BDT), R (GLO: UTC)
  std::vector<std::string> rinex2Types_;       // RINEX 2 "# / TYPES OF OBSERV", in file order
  std::map<char, std::vector<std::string>> columns_;  // per system: RINEX 3 code of each column, "" skip
  std::map<char, std::vector<std::size_t>> sortedColumns_;  // per system: columns in code order
  std::string line_;
  long lineNumber_ = 0;
  bool haveLine_ = false;  // line_ holds a line not consumed yet (read ahead)
  bool eof_ = false;
  ObservationEpoch pending_;
  bool havePending_ = false;
  std::vector<SlipMark> slips_;
  std::size_t skippedEpochs_ = 0;
  long recordLine_ = 0;        // line of the epoch line of the record just read
  GpsTime lastEpochTime_;      // of the last observation epoch returned by readRecord
  bool haveLastEpoch_ = false;
  // Header parsing state for continuation lines.
  char lastTypesSystem_ = 0;
  int expectedTypes_ = 0;
  // Announced number of observation types and the header line announcing it, per system
  // (RINEX 2: under ' ').
  std::map<char, std::pair<int, long>> announcedTypes_;
  int expectedGlonassSlots_ = 0;
};

}  // namespace slipguard::gnss
