#pragma once
// RTCM 3 broadcast ephemeris messages to and from the project's ephemeris types (RTCM 10403.3
// section 3.5.12 and its amendments): 1019 GPS (DF071-DF103, DF137), 1042 BeiDou (DF488-DF515),
// 1044 QZSS (DF429-DF457), 1045 Galileo F/NAV and 1046 Galileo I/NAV (DF252, DF286-DF317), and
// 1020 GLONASS (DF038, DF040, DF104-DF136). The Kepler messages share one field table per
// message, read by the decoder and written by the encoder, so the two cannot disagree.
// Weeks (1019/1044 DF076/DF452 10 bits, 1042 13 bits of BDT week, 1045/1046 DF289 12 bits of
// GST week, RINEX's Galileo week being GST + 1024) and the GLONASS day (1020 carries only times
// of day) are resolved nearest an approximate time; the transmission time, which none of the
// messages carries, is the time of week of that approximate time (the receiver time when the
// message arrived). Epochs are stored in GPST as ephemeris.h says.
// Decoded Galileo records get RINEX's data-sources word of the message (1045: F/NAV E5a-I with
// E5a/E1 clock, 258; 1046: I/NAV E1-B and E5b-I with E5b/E1 clock, 517) and the health bits of
// RINEX 3.04 Table A8; QZSS keeps the fit interval flag (0/1) as RINEX does; GLONASS's minusTauN
// is -DF124, its frame time tk seconds of the UTC week (RINEX 3.04 Table A10).
#include "slipguard/gnss/ephemeris.h"

#include <cstdint>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// True for the Kepler ephemeris message numbers 1019, 1042, 1044, 1045, 1046.
bool isRtcm3KeplerEphemeris(int messageNumber);

/// Decodes a 1019 / 1042 / 1044 / 1045 / 1046 payload (the number is its first 12 bits); false
/// with `problem` set for another number, a short payload or a satellite number out of range.
bool decodeRtcm3KeplerEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                                KeplerEphemeris& eph, std::string& problem);

/// The message of a Kepler ephemeris: 1019 GPS, 1042 BeiDou, 1044 QZSS, 1045 Galileo F/NAV,
/// 1046 Galileo I/NAV; each field rounded to its scale factor. Empty, with `problem` set, for
/// another system, a Galileo record of neither navigation type, or a value outside its field.
std::vector<std::uint8_t> encodeRtcm3KeplerEphemeris(const KeplerEphemeris& eph, std::string* problem = nullptr);

/// Decodes a 1020 payload; false with `problem` set for a short payload, a slot outside 1-24
/// or a frequency channel outside -7..13.
bool decodeRtcm3GlonassEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                                 GlonassEphemeris& eph, std::string& problem);

/// 1020 of a GLONASS ephemeris; empty, with `problem` set, for a value outside its field or a
/// toe that is not a whole quarter hour (DF110 counts 15-min intervals).
std::vector<std::uint8_t> encodeRtcm3GlonassEphemeris(const GlonassEphemeris& eph, std::string* problem = nullptr);

}  // namespace slipguard::gnss
