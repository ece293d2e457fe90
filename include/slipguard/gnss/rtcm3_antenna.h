#pragma once
// RTCM 3 antenna and receiver descriptors (RTCM 10403.3 tables 3.5-9, 3.5-10, 3.5-28): 1007
// antenna descriptor (DF029 count + DF030 characters, DF031 setup ID), 1008 adds the antenna
// serial number (DF032 + DF033), 1033 adds the receiver type, firmware version and serial
// number (DF227-DF232). The descriptor is the IGS antenna name "TYPE RADOME", as RINEX's ANT #
// / TYPE and ANTEX carry it, so a decoded stream's antenna finds its ANTEX entry.
#include <cstdint>
#include <string>
#include <vector>

namespace slipguard::gnss {

struct Rtcm3AntennaDescriptor {
  int station = 0;               // DF003
  std::string antenna;           // DF030, "TYPE RADOME"
  int setupId = 0;               // DF031
  std::string antennaSerial;     // DF033 (1008, 1033)
  std::string receiverType;      // DF228 (1033)
  std::string receiverFirmware;  // DF230 (1033)
  std::string receiverSerial;    // DF232 (1033)
  bool hasReceiver = false;      // from a 1033
};

/// Decodes a 1007, 1008 or 1033 payload into `out`: the fields the message carries are set, the
/// others left as they were (a 1007 after a 1033 keeps the receiver). False with `problem` set
/// for another number or a payload shorter than its character counts say.
bool decodeRtcm3AntennaDescriptor(const std::vector<std::uint8_t>& payload, Rtcm3AntennaDescriptor& out,
                                  std::string& problem);

/// 1033 of a descriptor; strings longer than 31 characters (DF029's limit) are cut to 31.
std::vector<std::uint8_t> encodeRtcm3AntennaDescriptor(const Rtcm3AntennaDescriptor& descriptor);

}  // namespace slipguard::gnss
