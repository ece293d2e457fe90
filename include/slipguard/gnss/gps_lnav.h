#pragma once
// GPS (and QZSS) L1 C/A LNAV ephemerides from subframes 1-3 (IS-GPS-200N section 20.3.3.3
// and 20.3.3.4, Tables 20-I and 20-III), whatever delivered the subframes (UBX RXM-SFRBX,
// another receiver's raw format). A record is assembled when subframe 3 arrives and the
// satellite's latest subframes 1 and 2 carry the same issue of data (IODC's 8 LSBs = IODE of
// 2 = IODE of 3, 20.3.4.4). Its transmission time is subframe 1's HOW time (TOW count x 6 s).
#include "slipguard/gnss/ephemeris.h"

#include <array>
#include <cstdint>
#include <map>

namespace slipguard::gnss {

class GpsLnavDecoder {
 public:
  enum class Result {
    Stored,        // a subframe 1-3 kept; the ephemeris is not complete (or not new) yet
    NewEphemeris,  // `out` holds an ephemeris not returned before for this satellite
    Repeated,      // `out` holds the last one again, from a later frame (its transmission time)
    NotEphemeris,  // subframes 4 and 5 (almanac, ionosphere/UTC) are not decoded
    Invalid,       // no TLM preamble, a subframe id outside 1-5, or a sqrt(A) of no GNSS orbit
  };

  /// `words`: the subframe's ten 30-bit words, data bits d1..d24 in bits 29..6 (already
  /// un-inverted, parity in bits 5..0, as u-blox delivers them). `near`: a time within half a
  /// week of transmission (the receiver epoch), to resolve the 10-bit week number.
  Result addSubframe(const SatId& sat, const std::array<std::uint32_t, 10>& words, const GpsTime& near,
                     KeplerEphemeris& out);

 private:
  struct Subframes {
    std::array<std::array<std::uint32_t, 10>, 3> words{};
    std::array<bool, 3> present{};
  };
  struct Issue {
    double iode = -1, iodc = -1, toe = -1, toc = -1;
    bool operator==(const Issue& o) const { return iode == o.iode && iodc == o.iodc && toe == o.toe && toc == o.toc; }
  };
  std::map<SatId, Subframes> subframes_;
  std::map<SatId, Issue> returned_;
};

/// URA index N (0-15) -> nominal URA in metres (IS-GPS-200N 20.3.3.3.1.3: 2^(1+N/2) for N <= 6,
/// 2^(N-2) above, written to one decimal as in the ICD); N = 15 ("no accuracy prediction")
/// gives 8192 m, the value RTKLIB writes.
double gpsUraMetres(int index);
/// Curve fit interval in hours from the fit interval flag and IODC (IS-GPS-200N 20.3.4.4 and
/// Table 20-XII): flag 0 is 4 h; flag 1 is 6 h except the IODCs the table lists.
double gpsFitIntervalHours(int flag, int iodc);

}  // namespace slipguard::gnss
