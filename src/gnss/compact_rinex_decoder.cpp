// CompactRinexDecoder: Compact RINEX 1.0 / 3.0 back to RINEX 2 / 3 observation text (Hatanaka
// 2008, section 3; RINEX 2.11 Table A2 and RINEX 3.04 Table A3 for the layout written back).
#include "slipguard/gnss/compact_rinex_decoder.h"

#include "slipguard/core/error.h"

#include <istream>
#include <set>

namespace slipguard::gnss {

namespace {

std::string label(const std::string& line) { return line.size() > 60 ? line.substr(60) : std::string(); }

// Text differencing (Hatanaka 2008, 3.1): ' ' keeps the old character, '&' makes it a blank,
// anything else replaces it; characters past the end of the difference are kept.
void applyTextDifference(std::string& old, const std::string& diff) {
  if (old.size() < diff.size()) old.resize(diff.size(), ' ');
  for (std::size_t i = 0; i < diff.size(); ++i) {
    if (diff[i] == '&')
      old[i] = ' ';
    else if (diff[i] != ' ')
      old[i] = diff[i];
  }
}

void trimRight(std::string& s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
}

// A whole decimal integer with an optional minus sign, nothing else.
bool parseInteger(const std::string& s, std::size_t begin, std::int64_t& value) {
  std::size_t i = begin;
  const bool negative = i < s.size() && s[i] == '-';
  if (negative) ++i;
  if (i >= s.size()) return false;
  std::int64_t v = 0;
  for (; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    if (__builtin_mul_overflow(v, 10, &v) || __builtin_add_overflow(v, s[i] - '0', &v)) return false;
  }
  value = negative ? -v : v;
  return true;
}

// Largest magnitude an F14.3 observation (or an F15.12 clock) can hold, in its integer units.
constexpr std::int64_t kLargestField = 9999999999999LL;

}  // namespace

CompactRinexDecoder::CompactRinexDecoder(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {
  readHeader();
}

bool CompactRinexDecoder::isCompactRinex(const std::string& firstLine) {
  return firstLine.find("COMPACT RINEX FORMAT") != std::string::npos &&
         label(firstLine).find("CRINEX VERS") != std::string::npos;
}

bool CompactRinexDecoder::readLine(std::string& line) {
  if (!std::getline(in_, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++lineNumber_;
  return true;
}

void CompactRinexDecoder::fail(const std::string& message) const { throw Error(message, name_, lineNumber_); }

// The CRINEX header (two lines) and the RINEX header after it, copied; the observation types
// per system are what the data lines are cut by.
void CompactRinexDecoder::readHeader() {
  std::string line;
  if (!readLine(line) || !isCompactRinex(line))
    fail("expected 'CRINEX VERS   / TYPE' (COMPACT RINEX FORMAT) on the first line");
  const std::string version = line.substr(0, 20);
  if (version.find("1.0") != std::string::npos)
    version3_ = false;
  else if (version.find("3.") != std::string::npos)
    version3_ = true;
  else
    fail("unsupported Compact RINEX version '" + version + "' (expected 1.0 or 3.0)");
  if (!readLine(line) || label(line).find("CRINEX PROG / DATE") == std::string::npos)
    fail("expected 'CRINEX PROG / DATE' on the second line");
  for (;;) {
    if (!readLine(line)) fail("the file ends in the header (no 'END OF HEADER')");
    out_.push_back(line);
    const std::string lab = label(line);
    if (lab.find("END OF HEADER") != std::string::npos) break;
    if (!version3_ && lab.find("# / TYPES OF OBSERV") != std::string::npos) {
      std::int64_t n = 0;
      std::string count = line.substr(0, 6);
      const auto first = count.find_first_not_of(' ');
      if (first == std::string::npos) continue;  // a continuation line
      if (!parseInteger(count, first, n) || n < 1 || n > 99) fail("bad number of observation types");
      typeCount_['*'] = static_cast<int>(n);
    } else if (version3_ && lab.find("SYS / # / OBS TYPES") != std::string::npos && line[0] != ' ') {
      std::int64_t n = 0;
      std::string count = line.substr(3, 3);
      const auto first = count.find_first_not_of(' ');
      if (first == std::string::npos || !parseInteger(count, first, n) || n < 1 || n > 999)
        fail("bad number of observation types");
      typeCount_[line[0]] = static_cast<int>(n);
    }
  }
  if (typeCount_.empty()) fail("no observation types in the header");
}

bool CompactRinexDecoder::nextLine(std::string& line) {
  while (out_.empty()) {
    std::string diff;
    if (!readLine(diff)) return false;
    if (diff.empty()) continue;  // a blank line between epochs carries nothing
    decodeEpoch(diff);
  }
  line = std::move(out_.front());
  out_.pop_front();
  return true;
}

// One numeric field (Hatanaka 2008, 3.2): "n&v" starts a series of order n with the value v,
// a bare integer is the next difference of the order reached so far (1, 2, ... up to n).
bool CompactRinexDecoder::decodeValue(const std::string& field, Differences& s, std::int64_t& value) const {
  if (field.empty()) {
    s.order = -1;  // blank: the next value must start again with "n&"
    return false;
  }
  const std::size_t amp = field.find('&');
  std::int64_t x = 0;
  if (amp != std::string::npos) {
    if (amp != 1 || field[0] < '0' || field[0] > '9' || !parseInteger(field, 2, x))
      fail("bad initialisation field '" + field + "' (expected n&integer)");
    s.order = field[0] - '0';
    s.count = 0;
    s.d.assign(static_cast<std::size_t>(s.order) + 1, 0);
    s.d[0] = x;
  } else {
    if (!parseInteger(field, 0, x)) fail("bad field '" + field + "' (expected an integer)");
    if (s.order < 0) fail("difference '" + field + "' without a preceding 'n&' initialisation");
    const int m = std::min(s.count + 1, s.order);
    s.d[static_cast<std::size_t>(m)] = x;
    for (int k = m - 1; k >= 0; --k)
      if (__builtin_add_overflow(s.d[k], s.d[k + 1], &s.d[k])) fail("field '" + field + "' overflows");
    s.count = m;
  }
  if (s.d[0] > kLargestField || s.d[0] < -kLargestField) fail("value out of range of its RINEX field");
  value = s.d[0];
  return true;
}

// Fixed-point text of value / 10^decimals, right-justified in `width` columns.
std::string CompactRinexDecoder::formatFixed(std::int64_t value, int decimals, int width) {
  std::int64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const bool negative = value < 0;
  const std::uint64_t a = negative ? 0 - static_cast<std::uint64_t>(value) : static_cast<std::uint64_t>(value);
  std::string frac = std::to_string(a % static_cast<std::uint64_t>(scale));
  frac.insert(0, static_cast<std::size_t>(decimals) - frac.size(), '0');
  std::string s = (negative ? "-" : "") + std::to_string(a / static_cast<std::uint64_t>(scale)) + "." + frac;
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), ' ');
  return s;
}

void CompactRinexDecoder::decodeEpoch(const std::string& diff) {
  // The epoch line: complete when it starts with the marker, else differenced.
  const char marker = version3_ ? '>' : '&';
  if (diff[0] == marker) {
    epochLine_ = diff;
    if (!version3_) epochLine_[0] = ' ';
  } else {
    if (epochLine_.empty())
      fail(std::string("epoch line differenced against no earlier epoch (expected '") + marker + "' at its start)");
    applyTextDifference(epochLine_, diff);
  }
  // RINEX 2 epoch: flag in column 29, count 30-32, satellites from 33; RINEX 3: flag 32, count
  // 33-35, satellites from 42 in the CRINEX line (1-based columns).
  const std::size_t flagColumn = version3_ ? 31 : 28;
  const std::size_t satColumn = version3_ ? 41 : 32;
  if (epochLine_.size() < flagColumn + 4) fail("epoch line too short for its flag and count");
  const char flag = epochLine_[flagColumn];
  std::string countText = epochLine_.substr(flagColumn + 1, 3);
  const auto first = countText.find_first_not_of(' ');
  std::int64_t count = 0;
  if (flag < '0' || flag > '6' || first == std::string::npos || !parseInteger(countText, first, count) || count < 0)
    fail("bad epoch flag or count in the epoch line");
  const std::string epoch = epochLine_.substr(0, flagColumn + 4);

  if (flag >= '2' && flag <= '5') {
    // Event (RINEX 3.04 A3 / 2.11 A2): `count` special records follow, copied as they are.
    out_.push_back(epoch);
    std::string special;
    for (std::int64_t i = 0; i < count; ++i) {
      if (!readLine(special)) fail("the file ends inside the special records of an event");
      out_.push_back(special);
    }
    return;
  }

  std::vector<std::string> sats;
  for (std::int64_t i = 0; i < count; ++i) {
    const std::size_t c = satColumn + 3 * static_cast<std::size_t>(i);
    if (c + 3 > epochLine_.size()) fail("the epoch line lists fewer satellites than its count");
    sats.push_back(epochLine_.substr(c, 3));
  }

  // Receiver clock offset: its own differenced line, empty when there is none.
  std::string line;
  if (!readLine(line)) fail("the file ends before the clock offset line of an epoch");
  std::string clock;
  std::int64_t clockValue = 0;
  if (decodeValue(line, clock_, clockValue)) clock = formatFixed(clockValue, version3_ ? 12 : 9, version3_ ? 15 : 12);

  // Satellites that are not in this epoch lose their series (they restart with "n&").
  std::set<std::string> seen;
  std::vector<std::vector<std::string>> values(sats.size());
  std::vector<std::string> flags(sats.size());
  for (std::size_t i = 0; i < sats.size(); ++i) {
    if (!seen.insert(sats[i]).second) fail("satellite " + sats[i] + " twice in one epoch");
    if (!readLine(line)) fail("the file ends inside an epoch (data of " + sats[i] + " missing)");
    decodeSatellite(sats[i], line, values[i], flags[i]);
  }
  for (auto it = satellites_.begin(); it != satellites_.end();)
    it = seen.count(it->first) ? std::next(it) : satellites_.erase(it);

  if (version3_) {
    writeEpoch3(epoch, clock);
    for (std::size_t i = 0; i < sats.size(); ++i) {
      std::string out = sats[i];
      for (std::size_t k = 0; k < values[i].size(); ++k) {
        out += values[i][k];
        out += values[i][k].find_first_not_of(' ') == std::string::npos ? "  " : flags[i].substr(2 * k, 2);
      }
      trimRight(out);
      out_.push_back(out);
    }
  } else {
    writeEpoch2(epoch, static_cast<int>(count), clock, sats);
    for (std::size_t i = 0; i < sats.size(); ++i) {
      std::string out;
      for (std::size_t k = 0; k < values[i].size(); ++k) {
        out += values[i][k];
        out += values[i][k].find_first_not_of(' ') == std::string::npos ? "  " : flags[i].substr(2 * k, 2);
        if (k % 5 == 4 || k + 1 == values[i].size()) {  // five observations per line (2.11 A2)
          trimRight(out);
          out_.push_back(out);
          out.clear();
        }
      }
    }
  }
}

// One satellite's data line: one field per observable, separated by single blanks (an empty
// field is a blank observation), then after a blank the differenced LLI/SSI text.
void CompactRinexDecoder::decodeSatellite(const std::string& sat, const std::string& line,
                                          std::vector<std::string>& fields, std::string& flags) {
  const auto types = typeCount_.find(version3_ ? sat[0] : '*');
  if (types == typeCount_.end()) fail("satellite " + sat + " of a system without observation types in the header");
  const auto n = static_cast<std::size_t>(types->second);
  SatelliteState& state = satellites_[sat];
  if (state.values.size() != n) state.values.assign(n, Differences{});
  fields.assign(n, std::string(14, ' '));
  std::size_t p = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::string field;
    if (p <= line.size()) {
      const std::size_t q = line.find(' ', p);
      field = line.substr(p, q == std::string::npos ? std::string::npos : q - p);
      p = q == std::string::npos ? line.size() + 1 : q + 1;
    }
    std::int64_t value = 0;
    if (decodeValue(field, state.values[k], value)) fields[k] = formatFixed(value, 3, 14);
  }
  if (p <= line.size()) applyTextDifference(state.flags, line.substr(p));
  flags = state.flags;
  if (flags.size() < 2 * n) flags.resize(2 * n, ' ');
}

// RINEX 2.11 Table A2: epoch, flag, count, then 12 satellites per line (continuation lines
// from column 33), the receiver clock offset F12.9 in columns 69-80 of the first line.
void CompactRinexDecoder::writeEpoch2(const std::string& epoch, int count, const std::string& clock,
                                      const std::vector<std::string>& sats) {
  std::string line = epoch;
  for (int i = 0; i < count; ++i) {
    if (i > 0 && i % 12 == 0) {
      if (i == 12 && !clock.empty()) {
        line.resize(68, ' ');
        line += clock;
      }
      out_.push_back(line);
      line = std::string(32, ' ');
    }
    line += sats[static_cast<std::size_t>(i)];
  }
  if (count <= 12 && !clock.empty()) {
    line.resize(68, ' ');
    line += clock;
  }
  out_.push_back(line);
}

// RINEX 3.04 Table A3: the epoch line, the receiver clock offset F15.12 from column 42.
void CompactRinexDecoder::writeEpoch3(const std::string& epoch, const std::string& clock) {
  std::string line = epoch;
  if (!clock.empty()) {
    line.resize(41, ' ');
    line += clock;
  }
  out_.push_back(line);
}

}  // namespace slipguard::gnss
