#include "slipguard/gnss/galileo_inav.h"

#include "navigation_bits.h"

#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kSemicircle = 3.1415926535898;  // Galileo OS SIS ICD 5.1.1 uses the GPS value
constexpr int kGstWeekZero = 1024;               // GST week 0 began at GPS week 1024 (ICD 5.1.2)

// A stored 128-bit word as bits, for the field tables of ICD 4.3.5.
detail::NavigationBits wordBits(const std::array<std::uint8_t, 16>& w) {
  detail::NavigationBits b;
  for (std::uint8_t byte : w) b.append(byte, 8);
  return b;
}

double scaled(std::int64_t v, int exponent) { return static_cast<double>(v) * std::ldexp(1.0, exponent); }
double scaledU(std::uint64_t v, int exponent) { return static_cast<double>(v) * std::ldexp(1.0, exponent); }

}  // namespace

std::uint32_t crc24q(const std::uint8_t* bits, std::size_t count) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t in = (bits[i] & 1u) ^ ((crc >> 23) & 1u);
    crc = (crc << 1) & 0xFFFFFFu;
    if (in) crc ^= 0x864CFBu;  // the polynomial without its x^24 term
  }
  return crc;
}

double galileoSisaMetres(int index) {
  if (index < 0) return -1.0;
  if (index <= 49) return index * 0.01;
  if (index <= 74) return 0.5 + (index - 50) * 0.02;
  if (index <= 99) return 1.0 + (index - 75) * 0.04;
  if (index <= 125) return 2.0 + (index - 100) * 0.16;
  return -1.0;
}

GalileoInavDecoder::Result GalileoInavDecoder::addPage(const SatId& sat, const std::array<std::uint32_t, 8>& page,
                                                       KeplerEphemeris& out) {
  detail::NavigationBits bits;
  for (std::uint32_t w : page) bits.append(w, 32);
  constexpr std::size_t kOdd = 128;  // the odd part starts in the fifth word
  if (bits.unsignedField(0, 1) != 0 || bits.unsignedField(kOdd, 1) != 1) return Result::Invalid;
  // CRC over the even part's first 114 bits and the odd part's first 82 (ICD 4.3.2.1.1).
  std::vector<std::uint8_t> covered(bits.bits().begin(), bits.bits().begin() + 114);
  covered.insert(covered.end(), bits.bits().begin() + kOdd, bits.bits().begin() + kOdd + 82);
  if (crc24q(covered.data(), covered.size()) != bits.unsignedField(kOdd + 82, 24)) return Result::Invalid;
  if (bits.unsignedField(1, 1) != 0 || bits.unsignedField(kOdd + 1, 1) != 0) return Result::NotEphemeris;  // alert

  // The word: 112 data bits of the even part and 16 of the odd part (ICD Table 37).
  detail::NavigationBits word;
  for (std::size_t i = 2; i < 114; ++i) word.append(bits.bits()[i], 1);
  for (std::size_t i = kOdd + 2; i < kOdd + 18; ++i) word.append(bits.bits()[i], 1);
  const int type = static_cast<int>(word.unsignedField(0, 6));
  if (type < 1 || type > 5) return Result::NotEphemeris;
  Words& w = words_[sat];
  for (int i = 0; i < 16; ++i) w.data[type][i] = static_cast<std::uint8_t>(word.unsignedField(i * 8, 8));
  w.present[type] = true;
  for (int t = 1; t <= 5; ++t)
    if (!w.present[t]) return Result::Stored;

  const detail::NavigationBits w1 = wordBits(w.data[1]), w2 = wordBits(w.data[2]), w3 = wordBits(w.data[3]),
                               w4 = wordBits(w.data[4]), w5 = wordBits(w.data[5]);
  const auto iod = w1.unsignedField(6, 10);
  if (w2.unsignedField(6, 10) != iod || w3.unsignedField(6, 10) != iod || w4.unsignedField(6, 10) != iod)
    return Result::Stored;  // a batch change in progress
  if (static_cast<int>(w4.unsignedField(16, 6)) != sat.prn) return Result::Invalid;

  KeplerEphemeris e;
  e.sat = sat;
  e.galileoNav = GalileoNavType::INav;
  e.iode = static_cast<double>(iod);
  // Word 1 (ICD Table 40): toe, M0, e, sqrt(A).
  e.toeSeconds = static_cast<double>(w1.unsignedField(16, 14)) * 60.0;
  e.m0 = scaled(w1.signedField(30, 32), -31) * kSemicircle;
  e.e = scaledU(w1.unsignedField(62, 32), -33);
  e.sqrtA = scaledU(w1.unsignedField(94, 32), -19);
  // Word 2 (Table 41): Omega0, i0, omega, IDOT.
  e.omega0 = scaled(w2.signedField(16, 32), -31) * kSemicircle;
  e.i0 = scaled(w2.signedField(48, 32), -31) * kSemicircle;
  e.omega = scaled(w2.signedField(80, 32), -31) * kSemicircle;
  e.idot = scaled(w2.signedField(112, 14), -43) * kSemicircle;
  // Word 3 (Table 42): OmegaDot, delta n, harmonic corrections, SISA(E1,E5b).
  e.omegaDot = scaled(w3.signedField(16, 24), -43) * kSemicircle;
  e.deltaN = scaled(w3.signedField(40, 16), -43) * kSemicircle;
  e.cuc = scaled(w3.signedField(56, 16), -29);
  e.cus = scaled(w3.signedField(72, 16), -29);
  e.crc = scaled(w3.signedField(88, 16), -5);
  e.crs = scaled(w3.signedField(104, 16), -5);
  e.accuracy = galileoSisaMetres(static_cast<int>(w3.unsignedField(120, 8)));
  if (!(e.sqrtA > 1000.0 && e.sqrtA < 10000.0)) return Result::Invalid;  // no GNSS orbit (as the RINEX reader checks)
  // Word 4 (Table 43): Cic, Cis, toc and the E1/E5b clock (I/NAV).
  e.cic = scaled(w4.signedField(22, 16), -29);
  e.cis = scaled(w4.signedField(38, 16), -29);
  const double tocSeconds = static_cast<double>(w4.unsignedField(54, 14)) * 60.0;
  e.af0 = scaled(w4.signedField(68, 31), -34);
  e.af1 = scaled(w4.signedField(99, 21), -46);
  e.af2 = scaled(w4.signedField(120, 6), -59);
  // Word 5 (Table 44): group delays, signal health and validity, GST.
  e.tgd1 = scaled(w5.signedField(47, 10), -32);  // BGD(E1,E5a)
  e.tgd2 = scaled(w5.signedField(57, 10), -32);  // BGD(E1,E5b)
  const auto e5bHealth = w5.unsignedField(67, 2), e1bHealth = w5.unsignedField(69, 2);
  const auto e5bValidity = w5.unsignedField(71, 1), e1bValidity = w5.unsignedField(72, 1);
  // RINEX 3.04 Table A8 health bits: 0 E1-B DVS, 1-2 E1-B HS, 6 E5b DVS, 7-8 E5b HS.
  e.health = static_cast<double>(e1bValidity | (e1bHealth << 1) | (e5bValidity << 6) | (e5bHealth << 7));
  // Data sources: bit 0 I/NAV E1-B, bit 9 clock for E5b,E1 (RINEX 3.04 Table A8).
  e.codesOnL2 = 1 + 512;
  // GST seconds are GPST seconds (ICD 5.1.2).
  setBroadcastTimes(e, static_cast<int>(w5.unsignedField(73, 12)) + kGstWeekZero, static_cast<double>(w5.unsignedField(85, 20)),
                    tocSeconds);

  const Issue issue{e.iode, e.toeSeconds, tocSeconds};
  auto& last = returned_[sat];
  if (last == issue) return Result::Stored;
  last = issue;
  out = e;
  return Result::NewEphemeris;
}

}  // namespace slipguard::gnss
