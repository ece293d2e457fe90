// RinexObsReader: line reading and the epoch records of RINEX 3 (3.04 section 5.3, Table A3)
// and RINEX 2 (2.11 Table A1), cycle-slip records, epoch order. The header is read in
// rinex_obs_header.cpp.
#include "slipguard/gnss/rinex_obs_reader.h"

#include "rinex_obs_fields.h"
#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_input.h"

#include <algorithm>
#include <istream>

namespace slipguard::gnss {

using rinex_fields::column;
using rinex_fields::isBlank;
using rinex_fields::parseFlagDigit;
using rinex_fields::parseSat;
using rinex_fields::Parse;
using rinex_fields::parseDecimal;
using rinex_fields::parseInt;

namespace {
constexpr const char* kCategory = "rinex_obs";
}  // namespace

RinexObsReader::RinexObsReader(const std::string& path, WarningLog* warnings)
    : name_(path), warnings_(warnings ? warnings : &ownWarnings_) {
  input_ = std::make_unique<RinexInput>(path);  // plain, gzip, compress or Compact RINEX
  in_ = &input_->stream();
  readHeader();
}

RinexObsReader::RinexObsReader(std::istream& in, const std::string& name, WarningLog* warnings)
    : in_(&in), name_(name), warnings_(warnings ? warnings : &ownWarnings_) {
  readHeader();
}

RinexObsReader::~RinexObsReader() = default;

bool RinexObsReader::readLine() {
  if (haveLine_) {
    haveLine_ = false;
    return true;
  }
  if (eof_ || !std::getline(*in_, line_)) {
    eof_ = true;
    return false;
  }
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  ++lineNumber_;
  return true;
}

void RinexObsReader::warnAt(const std::string& message, long line) {
  warnings_->warn(kCategory, message, name_, line);
}

// ---------------------------------------------------------------------------------------------
// Epochs

bool RinexObsReader::parseEpochTime(int year, int month, int day, int hour, int minute, double second,
                                    GpsTime& t) const {
  if (year < 1980 || year > 2200 || month < 1 || month > 12 || day < 1 || day > 31 || hour < 0 || hour > 24 ||
      minute < 0 || minute > 59 || !(second >= 0.0) || second >= 61.0)
    return false;
  // Time system "GLO" is UTC (RINEX 3.04 Table A2 TIME OF FIRST OBS, RINEX 2.11 section
  // 5.1: "GLONASS is basically running on UTC ... the time tags are given in UTC"), not the
  // Moscow time UTC(SU) + 3 h of the GLONASS ICD; the nav reader stamps GLONASS records the same way.
  if (timeSystem_ == 'R') {
    t = GpsTime::fromUtc(CalendarTime{year, month, day, hour, minute, second});
    return true;
  }
  t = GpsTime::fromCalendar(year, month, day, hour, minute, second);
  if (timeSystem_ == 'C') t += kGpsMinusBdtSeconds;  // BDT = GPST - 14 s
  return true;
}

// One observation field, F14.3 then the LLI and SSI digits (RINEX 3.04 Table A3, RINEX 2.11
// Table A1). A number is right-justified in its 14 columns, so a line that ends inside a
// non-blank number has been cut (a truncated file): that is garbled, not a shorter value.
RinexObsReader::Field RinexObsReader::parseObservationField(std::size_t start, ObservationValue& v) const {
  double value = 0.0;
  const Parse p = parseDecimal(column(line_, start, 14), value);
  if (p == Parse::Bad || (p == Parse::Ok && line_.size() < start + 14)) return Field::Bad;
  if (!parseFlagDigit(start + 14 < line_.size() ? line_[start + 14] : ' ', v.lli) ||
      !parseFlagDigit(start + 15 < line_.size() ? line_[start + 15] : ' ', v.ssi))
    return Field::Bad;
  if (p == Parse::Blank) return Field::Blank;
  v.value = value;
  return Field::Value;
}

bool RinexObsReader::parseSatelliteValues3(const std::vector<std::string>& codes,
                                           const std::vector<std::size_t>& order, SatelliteObservation& sat) {
  // Fields in code order (so the map grows at its end); text past the last code is ignored.
  for (std::size_t i : order) {
    const std::size_t start = 3 + 16 * i;
    if (start >= line_.size()) continue;
    ObservationValue v;
    const Field f = parseObservationField(start, v);
    if (f == Field::Bad) return false;
    if (f == Field::Value) sat.values.emplace_hint(sat.values.end(), codes[i], v);
  }
  return true;
}

// One RINEX 2 data line: up to 5 fields from column 0, for the codes from `codeOffset` on.
bool RinexObsReader::parseSatelliteValues2(const std::vector<std::string>& codes, std::size_t codeOffset,
                                           SatelliteObservation& sat) {
  for (std::size_t i = 0; i < 5 && codeOffset + i < codes.size(); ++i) {
    const std::size_t start = 16 * i;
    if (start >= line_.size()) break;
    ObservationValue v;
    const Field f = parseObservationField(start, v);
    if (f == Field::Bad) return false;
    const std::string& code = codes[codeOffset + i];
    if (f == Field::Value && !code.empty()) sat.values.emplace(code, v);
  }
  return true;
}

// Epochs must advance: a repeated or earlier epoch (a concatenated or spliced file) would be
// positioned twice or out of order, and pairing a rover with a base epoch (EpochPairReader)
// assumes increasing times. Cycle-slip records carry the time of their epoch and are exempt.
// Over a list of files (rinex_obs_file_list.cpp) the end of one goes on with the next, and the
// epochs the next one repeats at its start are dropped here, with their own warning.
RinexObsReader::Record RinexObsReader::readRecord(ObservationEpoch& epoch) {
  for (;;) {
    const Record r = rinex2_ ? readRecord2(epoch) : readRecord3(epoch);
    if (r == Record::End && openNextFile()) continue;
    if (r != Record::Observations) return r;
    if (haveLastEpoch_ && !(epoch.time > lastEpochTime_) && joined_ && !epochFromThisFile_) {
      skipEpoch("epoch " + epoch.time.toCalendarString(7) + " GPST is in the previous file too (a duplicate where the files meet)",
                recordLine_);
      continue;
    }
    if (haveLastEpoch_ && !(epoch.time > lastEpochTime_)) {
      skipEpoch("epoch " + epoch.time.toCalendarString(7) + " GPST is not after the previous one (" +
                    lastEpochTime_.toCalendarString(7) + ")",
                recordLine_);
      continue;
    }
    lastEpochTime_ = epoch.time;
    haveLastEpoch_ = true;
    epochFromThisFile_ = true;
    return r;
  }
}

bool RinexObsReader::isEpochLine() const {
  return rinex2_ ? looksLikeEpochLine2() : !line_.empty() && line_[0] == '>';
}

void RinexObsReader::skipEpoch(const std::string& problem, long epochLine) {
  warnAt(problem + ": epoch skipped", epochLine);
  ++skippedEpochs_;
}

// The current line is not an epoch line: skip to the next one (one counted warning).
void RinexObsReader::skipToEpochLine() {
  const long first = lineNumber_;
  while (readLine() && !isEpochLine()) {}
  if (!eof_) haveLine_ = true;
  warnAt(std::string(rinex2_ ? "expected an epoch line" : "expected an epoch line starting with '>'") + " (lines " +
             std::to_string(first) + "-" + std::to_string(eof_ ? lineNumber_ : lineNumber_ - 1) + " skipped)",
         first);
  ++skippedEpochs_;
}

// Epoch flag (I1) and number of satellites or special records (I3) of the current epoch line.
// Event records (flags 2-5) and their special records are passed over here.
RinexObsReader::EpochStart RinexObsReader::readFlagAndCount(std::size_t flagColumn, std::size_t countColumn,
                                                             long& flag, long& count) {
  if (parseInt(column(line_, flagColumn, 1), flag) != Parse::Ok ||
      parseInt(column(line_, countColumn, 3), count) != Parse::Ok || flag < 0 || flag > 6 || count < 0) {
    // Its satellite lines are not epoch lines: skipToEpochLine passes them next.
    skipEpoch("garbled epoch flag or satellite count", lineNumber_);
    return EpochStart::Skipped;
  }
  if (flag >= 2 && flag <= 5) {
    for (long i = 0; i < count; ++i)
      if (!readLine()) return EpochStart::End;
    return EpochStart::Skipped;
  }
  return EpochStart::Data;
}

// Reads on to the next epoch line of observations or cycle slips (flag 0, 1 or 6), passing
// stray lines and event records; its line number goes to recordLine_. Data or End.
RinexObsReader::EpochStart RinexObsReader::nextDataEpochLine(std::size_t flagColumn, std::size_t countColumn,
                                                              long& flag, long& count) {
  for (;;) {
    if (!readLine()) return EpochStart::End;
    if (!isEpochLine()) {
      skipToEpochLine();
      continue;
    }
    recordLine_ = lineNumber_;
    const EpochStart start = readFlagAndCount(flagColumn, countColumn, flag, count);
    if (start != EpochStart::Skipped) return start;
  }
}

// Date and time of the current epoch line: the year (I4, or I2 in RINEX 2: 80-99 -> 19xx,
// 00-79 -> 20xx), then month, day, hour, minute as I2 three columns apart, the seconds (F11.7)
// right after the minute, and the optional receiver clock offset.
bool RinexObsReader::parseEpochLineTime(std::size_t yearColumn, std::size_t yearWidth, std::size_t monthColumn,
                                        std::size_t clockColumn, std::size_t clockWidth,
                                        ObservationEpoch& epoch) const {
  long y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double s = 0.0;
  const std::size_t m = monthColumn;
  if (parseInt(column(line_, yearColumn, yearWidth), y) != Parse::Ok || parseInt(column(line_, m, 2), mo) != Parse::Ok ||
      parseInt(column(line_, m + 3, 2), d) != Parse::Ok || parseInt(column(line_, m + 6, 2), h) != Parse::Ok ||
      parseInt(column(line_, m + 9, 2), mi) != Parse::Ok || parseDecimal(column(line_, m + 11, 11), s) != Parse::Ok)
    return false;
  if (yearWidth == 2) y = y < 80 ? 2000 + y : 1900 + y;
  if (!parseEpochTime(int(y), int(mo), int(d), int(h), int(mi), s, epoch.time)) return false;
  epoch.receiverClockOffset = 0.0;
  return parseDecimal(column(line_, clockColumn, clockWidth), epoch.receiverClockOffset) != Parse::Bad;
}

// RINEX 3 epoch line (Table A3): "> yyyy mm dd hh mm ss.sssssss  f nnn      clock-offset".
RinexObsReader::Record RinexObsReader::readRecord3(ObservationEpoch& epoch) {
  for (;;) {
    long flag = 0, count = 0;
    if (nextDataEpochLine(31, 32, flag, count) == EpochStart::End) return Record::End;
    const long epochLine = recordLine_;
    epoch.flag = static_cast<int>(flag);
    std::string problem = parseEpochLineTime(2, 4, 7, 41, 15, epoch) ? "" : "garbled epoch time";
    epoch.satellites.clear();
    epoch.satellites.reserve(static_cast<std::size_t>(std::min(count, 200L)));
    for (long k = 0; k < count; ++k) {
      if (!readLine()) {
        skipEpoch("file ends inside an epoch (" + std::to_string(k) + " of " + std::to_string(count) +
                      " satellite lines)",
                  epochLine);
        return Record::End;
      }
      if (isEpochLine()) {
        haveLine_ = true;
        problem = "epoch announces " + std::to_string(count) + " satellites but only " + std::to_string(k) +
                  " lines follow";
        break;
      }
      if (!problem.empty()) continue;
      SatelliteObservation sat;
      if (!parseSat(column(line_, 0, 3), 'G', sat.sat)) {
        problem = "garbled satellite id on line " + std::to_string(lineNumber_);
        continue;
      }
      const auto codes = columns_.find(sat.sat.systemChar());
      if (codes == columns_.end()) {
        warnAt("satellite " + sat.sat.toString() + " of a system without observation types: left out", lineNumber_);
        continue;
      }
      if (!parseSatelliteValues3(codes->second, sortedColumns_[codes->first], sat)) {
        problem = "garbled observation on line " + std::to_string(lineNumber_);
        continue;
      }
      epoch.satellites.push_back(std::move(sat));
    }
    if (!problem.empty()) {
      skipEpoch(problem, epochLine);
      continue;
    }
    return flag == 6 ? Record::Slips : Record::Observations;
  }
}

// A RINEX 2 epoch line: " yy mm dd hh mm ss.sssssss  f nnn..." (decimal point at column 18,
// the flag digit at column 28). Data lines have their points at columns 10, 26, 42, ...
// An event line may leave the time blank: columns 0-27 blank and an event flag 2-5 at 28 (a
// data line has a decimal point at column 26 whenever anything stands before column 28).
bool RinexObsReader::looksLikeEpochLine2() const {
  if (line_.size() < 29) return false;
  if (line_[28] >= '2' && line_[28] <= '5' && isBlank(column(line_, 0, 28))) return true;
  if (line_[18] != '.') return false;
  for (int c : {0, 3, 6, 9, 12})
    if (line_[c] != ' ') return false;
  for (int c : {2, 5, 8, 11, 14})
    if (line_[c] < '0' || line_[c] > '9') return false;
  return line_[28] >= '0' && line_[28] <= '9';
}

RinexObsReader::Record RinexObsReader::readRecord2(ObservationEpoch& epoch) {
  for (;;) {
    long flag = 0, count = 0;
    if (nextDataEpochLine(28, 29, flag, count) == EpochStart::End) return Record::End;
    const long epochLine = recordLine_;
    epoch.flag = static_cast<int>(flag);
    std::string problem = parseEpochLineTime(1, 2, 4, 68, 12, epoch) ? "" : "garbled epoch time";

    // Satellite list: 12 per line from column 32, continuation lines indented the same.
    std::vector<SatId> sats;
    const char defaultSystem = header_.fileSystem == 'M' ? 'G' : header_.fileSystem;
    for (long i = 0; i < count; ++i) {
      if (i > 0 && i % 12 == 0) {
        if (!readLine()) {
          skipEpoch("file ends inside an epoch's satellite list", epochLine);
          return Record::End;
        }
        if (isEpochLine()) {
          haveLine_ = true;
          problem = "satellite list shorter than announced";
          break;
        }
      }
      SatId sat;
      if (!parseSat(column(line_, 32 + 3 * (i % 12), 3), defaultSystem, sat)) {
        problem = "garbled satellite id in the list";
        sat = SatId{};
      }
      sats.push_back(sat);
    }
    epoch.satellites.clear();
    epoch.satellites.reserve(sats.size());
    const std::size_t linesPerSat = (rinex2Types_.size() + 4) / 5;
    bool resync = false;
    for (std::size_t k = 0; k < sats.size() && !resync; ++k) {
      SatelliteObservation sat;
      sat.sat = sats[k];
      const auto codes = columns_.find(sat.sat.systemChar());
      for (std::size_t j = 0; j < linesPerSat; ++j) {
        if (!readLine()) {
          skipEpoch("file ends inside an epoch", epochLine);
          return Record::End;
        }
        if (isEpochLine()) {
          haveLine_ = true;
          problem = "epoch announces " + std::to_string(count) + " satellites but fewer observation lines follow";
          resync = true;
          break;
        }
        if (!problem.empty() || codes == columns_.end()) continue;
        if (!parseSatelliteValues2(codes->second, 5 * j, sat))
          problem = "garbled observation on line " + std::to_string(lineNumber_);
      }
      if (problem.empty() && codes != columns_.end()) epoch.satellites.push_back(std::move(sat));
    }
    if (!problem.empty()) {
      skipEpoch(problem, epochLine);
      continue;
    }
    return flag == 6 ? Record::Slips : Record::Observations;
  }
}

void RinexObsReader::applySlips(ObservationEpoch& epoch) {
  for (const auto& mark : slips_) {
    if (mark.time != epoch.time) continue;
    for (auto& sat : epoch.satellites) {
      if (sat.sat != mark.sat) continue;
      const auto it = sat.values.find(mark.code);
      if (it != sat.values.end()) it->second.lli |= 1;
    }
  }
  // Marks for this epoch or earlier ones are used up; later ones wait for their epoch.
  slips_.erase(std::remove_if(slips_.begin(), slips_.end(), [&](const SlipMark& m) { return m.time <= epoch.time; }),
               slips_.end());
}

bool RinexObsReader::next(ObservationEpoch& epoch) {
  auto stash = [&](const ObservationEpoch& slipRecord) {
    for (const auto& sat : slipRecord.satellites)
      for (const auto& [code, value] : sat.values)
        if (!code.empty() && code[0] == 'L') slips_.push_back({slipRecord.time, sat.sat, code});
  };
  while (!havePending_) {
    const Record r = readRecord(pending_);
    if (r == Record::End) return false;
    if (r == Record::Slips) {
      stash(pending_);
      continue;
    }
    havePending_ = true;
    applySlips(pending_);
  }
  // Read ahead one record: cycle-slip records (flag 6) follow the epoch they belong to.
  ObservationEpoch ahead;
  for (;;) {
    const Record r = readRecord(ahead);
    if (r == Record::Slips) {
      stash(ahead);
      applySlips(pending_);
      continue;
    }
    epoch = std::move(pending_);
    if (r == Record::End) {
      havePending_ = false;
    } else {
      pending_ = std::move(ahead);
      applySlips(pending_);
    }
    return true;
  }
}

}  // namespace slipguard::gnss
