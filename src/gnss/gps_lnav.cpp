#include "slipguard/gnss/gps_lnav.h"

#include "navigation_bits.h"

#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kSemicircle = 3.1415926535898;  // IS-GPS-200 20.3.3.4.3: the ICD's value of pi
constexpr std::uint64_t kPreamble = 0x8B;        // TLM word bits 1-8 (20.3.3.1)

// The 24 data bits of each word, concatenated: bit b (1..24) of word w (1..10) of the ICD's
// tables is position (w - 1) * 24 + (b - 1) here.
detail::NavigationBits dataBits(const std::array<std::uint32_t, 10>& words) {
  detail::NavigationBits bits;
  for (std::uint32_t w : words) bits.append((w >> 6) & 0xFFFFFFu, 24);
  return bits;
}

constexpr std::size_t at(int word, int bit) { return static_cast<std::size_t>((word - 1) * 24 + (bit - 1)); }

// A 32-bit field split into 8 MSBs at the end of one word and 24 LSBs filling the next.
std::uint64_t split32(const detail::NavigationBits& b, int word) {
  return (b.unsignedField(at(word, 17), 8) << 24) | b.unsignedField(at(word + 1, 1), 24);
}
std::int64_t splitSigned32(const detail::NavigationBits& b, int word) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(split32(b, word)));
}

// Curve fit interval in hours from the fit interval flag and IODC (IS-GPS-200N 20.3.4.4 and
// Table 20-XII, operational satellites): flag 0 is 4 h; flag 1 is 6 h except the listed IODCs.
double fitIntervalHours(int flag, int iodc) {
  if (flag == 0) return 4.0;
  if (iodc >= 240 && iodc <= 247) return 8.0;
  if ((iodc >= 248 && iodc <= 255) || iodc == 496) return 14.0;
  if ((iodc >= 497 && iodc <= 503) || (iodc >= 1021 && iodc <= 1023)) return 26.0;
  if (iodc >= 504 && iodc <= 510) return 50.0;
  if (iodc == 511 || (iodc >= 752 && iodc <= 756)) return 74.0;
  if (iodc >= 757 && iodc <= 763) return 98.0;
  if ((iodc >= 764 && iodc <= 767) || (iodc >= 1008 && iodc <= 1010)) return 122.0;
  if (iodc >= 1011 && iodc <= 1020) return 146.0;
  return 6.0;
}

}  // namespace

double gpsFitIntervalHours(int flag, int iodc) { return fitIntervalHours(flag, iodc); }

double gpsUraMetres(int index) {
  static const double nominal[16] = {2.0, 2.8, 4.0, 5.7, 8.0, 11.3, 16.0, 32.0, 64.0,
                                     128.0, 256.0, 512.0, 1024.0, 2048.0, 4096.0, 8192.0};
  return index >= 0 && index < 16 ? nominal[index] : 8192.0;
}

GpsLnavDecoder::Result GpsLnavDecoder::addSubframe(const SatId& sat, const std::array<std::uint32_t, 10>& words,
                                                   const GpsTime& near, KeplerEphemeris& out) {
  const detail::NavigationBits probe = dataBits(words);
  if (probe.unsignedField(at(1, 1), 8) != kPreamble) return Result::Invalid;
  const int id = static_cast<int>(probe.unsignedField(at(2, 20), 3));  // HOW subframe ID
  if (id < 1 || id > 5) return Result::Invalid;
  if (id > 3) return Result::NotEphemeris;
  Subframes& s = subframes_[sat];
  s.words[id - 1] = words;
  s.present[id - 1] = true;
  // Assembled when subframe 3, the last of the three, arrives (as convbin does; the latest
  // subframes 1 and 2 may be of an earlier frame if their issue of data agrees).
  if (id != 3 || !(s.present[0] && s.present[1])) return Result::Stored;

  const detail::NavigationBits b1 = dataBits(s.words[0]), b2 = dataBits(s.words[1]), b3 = dataBits(s.words[2]);
  // Subframe 1 (Table 20-I, 20.3.3.3).
  const int iodc = static_cast<int>((b1.unsignedField(at(3, 23), 2) << 8) | b1.unsignedField(at(8, 1), 8));
  const int iode2 = static_cast<int>(b2.unsignedField(at(3, 1), 8));
  const int iode3 = static_cast<int>(b3.unsignedField(at(10, 1), 8));
  if (iode2 != iode3 || (iodc & 0xFF) != iode2) return Result::Stored;  // a cutover in progress

  KeplerEphemeris e;
  e.sat = sat;
  const double tow = static_cast<double>(b1.unsignedField(at(2, 1), 17)) * 6.0;  // HOW TOW count
  const int truncatedWeek = static_cast<int>(b1.unsignedField(at(3, 1), 10));
  e.codesOnL2 = static_cast<double>(b1.unsignedField(at(3, 11), 2));
  e.accuracy = gpsUraMetres(static_cast<int>(b1.unsignedField(at(3, 13), 4)));
  e.health = static_cast<double>(b1.unsignedField(at(3, 17), 6));
  e.l2pFlag = static_cast<double>(b1.unsignedField(at(4, 1), 1));
  e.tgd1 = static_cast<double>(b1.signedField(at(7, 17), 8)) * std::ldexp(1.0, -31);
  e.iodc = iodc;
  const double tocSeconds = static_cast<double>(b1.unsignedField(at(8, 9), 16)) * 16.0;
  e.af2 = static_cast<double>(b1.signedField(at(9, 1), 8)) * std::ldexp(1.0, -55);
  e.af1 = static_cast<double>(b1.signedField(at(9, 9), 16)) * std::ldexp(1.0, -43);
  e.af0 = static_cast<double>(b1.signedField(at(10, 1), 22)) * std::ldexp(1.0, -31);
  // Subframe 2 (Table 20-III).
  e.iode = iode2;
  e.crs = static_cast<double>(b2.signedField(at(3, 9), 16)) * std::ldexp(1.0, -5);
  e.deltaN = static_cast<double>(b2.signedField(at(4, 1), 16)) * std::ldexp(1.0, -43) * kSemicircle;
  e.m0 = static_cast<double>(splitSigned32(b2, 4)) * std::ldexp(1.0, -31) * kSemicircle;
  e.cuc = static_cast<double>(b2.signedField(at(6, 1), 16)) * std::ldexp(1.0, -29);
  e.e = static_cast<double>(split32(b2, 6)) * std::ldexp(1.0, -33);
  e.cus = static_cast<double>(b2.signedField(at(8, 1), 16)) * std::ldexp(1.0, -29);
  e.sqrtA = static_cast<double>(split32(b2, 8)) * std::ldexp(1.0, -19);
  e.toeSeconds = static_cast<double>(b2.unsignedField(at(10, 1), 16)) * 16.0;
  e.fitInterval = fitIntervalHours(static_cast<int>(b2.unsignedField(at(10, 17), 1)), iodc);
  // Subframe 3 (Table 20-III).
  e.cic = static_cast<double>(b3.signedField(at(3, 1), 16)) * std::ldexp(1.0, -29);
  e.omega0 = static_cast<double>(splitSigned32(b3, 3)) * std::ldexp(1.0, -31) * kSemicircle;
  e.cis = static_cast<double>(b3.signedField(at(5, 1), 16)) * std::ldexp(1.0, -29);
  e.i0 = static_cast<double>(splitSigned32(b3, 5)) * std::ldexp(1.0, -31) * kSemicircle;
  e.crc = static_cast<double>(b3.signedField(at(7, 1), 16)) * std::ldexp(1.0, -5);
  e.omega = static_cast<double>(splitSigned32(b3, 7)) * std::ldexp(1.0, -31) * kSemicircle;
  e.omegaDot = static_cast<double>(b3.signedField(at(9, 1), 24)) * std::ldexp(1.0, -43) * kSemicircle;
  e.idot = static_cast<double>(b3.signedField(at(10, 9), 14)) * std::ldexp(1.0, -43) * kSemicircle;
  if (!(e.sqrtA > 1000.0 && e.sqrtA < 10000.0)) return Result::Invalid;  // no GNSS orbit (as the RINEX reader checks)

  // The week: the 10-bit WN of transmission resolved near the receiver time, then moved to
  // the week of toe (the RINEX week, "to go with TOE") when toe lies across a week boundary
  // from the transmission; the transmission time is then counted from that week.
  setBroadcastTimes(e, resolveWeekRollover(truncatedWeek, 1024, near), tow, tocSeconds);

  const Issue issue{e.iode, e.iodc, e.toeSeconds, tocSeconds};
  auto& last = returned_[sat];
  out = e;
  if (last == issue) return Result::Repeated;
  last = issue;
  return Result::NewEphemeris;
}

}  // namespace slipguard::gnss
