#pragma once
// RTCM 3 broadcast ephemeris messages to the project's ephemeris types: 1019 GPS (RTCM 10403.3
// table 3.5-21, DF071-DF103 and DF137). The week DF076 (10 bits) is resolved nearest an
// approximate time; the transmission time, which 1019 does not carry, is the time of week of
// that approximate time (the receiver time when the message arrived).
#include "slipguard/gnss/ephemeris.h"

#include <cstdint>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// Decodes a 1019 payload; false with `problem` set for a short payload or a PRN outside 1-32.
bool decodeRtcm3GpsEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                             KeplerEphemeris& eph, std::string& problem);

}  // namespace slipguard::gnss
