#pragma once
// RTCM 3 broadcast ephemeris messages to the project's ephemeris types: 1019 GPS (RTCM 10403.3
// table 3.5-21, DF071-DF103 and DF137) and 1042 BeiDou (RTCM 10403.3 amendment, DF488-DF515).
// The week (1019 DF076, 10 bits; 1042 DF489, 13 bits of BDT week) is resolved nearest an
// approximate time; the transmission time, which neither message carries, is the time of week
// of that approximate time (the receiver time when the message arrived). BeiDou epochs are
// stored in GPST (BDT + 14 s), its week and seconds of week in BDT, as ephemeris.h says.
#include "slipguard/gnss/ephemeris.h"

#include <cstdint>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// Decodes a 1019 payload; false with `problem` set for a short payload or a PRN outside 1-32.
bool decodeRtcm3GpsEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                             KeplerEphemeris& eph, std::string& problem);

/// Decodes a 1042 payload; false with `problem` set for a short payload or a PRN outside 1-63.
bool decodeRtcm3BeidouEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                                KeplerEphemeris& eph, std::string& problem);

}  // namespace slipguard::gnss
