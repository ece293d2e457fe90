#pragma once
// Galileo I/NAV ephemerides from nominal E1-B pages (Galileo OS SIS ICD issue 2.0, section
// 4.3.2 page layout, 4.3.5 word types 1-5, 5.1 parameters), whatever delivered the pages.
// A page is accepted when its even and odd parts are in order and its CRC-24Q (4.3.2.1.1,
// computed over the 196 bits before it) holds; a record is complete when words 1-4 carry one
// IODnav and word 5 (health, group delays, GST week and time) has been received.
#include "slipguard/gnss/ephemeris.h"

#include <array>
#include <cstdint>
#include <map>

namespace slipguard::gnss {

class GalileoInavDecoder {
 public:
  enum class Result {
    Stored,        // a word of types 1-5 kept; no new complete ephemeris yet
    NewEphemeris,  // `out` holds an ephemeris not returned before for this satellite
    NotEphemeris,  // an alert page or another word type (almanac, SAR, spare, ...)
    Invalid,       // even/odd parts out of order, the CRC fails, word 4 names another
                   // satellite, or a sqrt(A) of no GNSS orbit
  };

  /// `page`: the 240 bits of a nominal page, even part in bits 0-119 of the first four words
  /// and odd part in bits 0-119 of the last four, MSB first (the layout of UBX RXM-SFRBX).
  Result addPage(const SatId& sat, const std::array<std::uint32_t, 8>& page, KeplerEphemeris& out);

 private:
  struct Words {
    std::array<std::array<std::uint8_t, 16>, 6> data{};  // 128-bit words by type 0-5
    std::array<bool, 6> present{};
  };
  struct Issue {
    double iod = -1, toe = -1, toc = -1;
    bool operator==(const Issue& o) const { return iod == o.iod && toe == o.toe && toc == o.toc; }
  };
  std::map<SatId, Words> words_;
  std::map<SatId, Issue> returned_;
};

/// CRC-24Q (the RTCM 3 / Galileo polynomial 0x1864CFB, initial value 0) of a bit string.
std::uint32_t crc24q(const std::uint8_t* bits, std::size_t count);
/// Signal-in-space accuracy index -> metres (Galileo OS SIS ICD 5.1.12); -1 for "no accuracy
/// prediction available" (255) and the spare indices.
double galileoSisaMetres(int index);

}  // namespace slipguard::gnss
