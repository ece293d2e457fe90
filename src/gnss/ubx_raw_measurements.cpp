#include "slipguard/gnss/ubx_raw_measurements.h"

#include "ubx_fields.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {
namespace {
constexpr std::size_t kHeaderBytes = 16, kMeasurementBytes = 32;
constexpr int kMaxCarrierStdIndex = 5;  // RTKLIB's CPSTD_VALID: 5 * 0.004 m
bool printable(double v) { return std::isfinite(v) && std::fabs(v) < 1e9; }
}  // namespace

bool ubxSatellite(int gnssId, int svId, SatId& sat) {
  switch (gnssId) {
    case 0: sat = {GnssSystem::Gps, svId}; return svId >= 1 && svId <= 32;
    case 1: sat = {GnssSystem::Sbas, svId - 100}; return svId >= 120 && svId <= 158;
    case 2: sat = {GnssSystem::Galileo, svId}; return svId >= 1 && svId <= 36;
    case 3: sat = {GnssSystem::Beidou, svId}; return svId >= 1 && svId <= 63;
    case 5: sat = {GnssSystem::Qzss, svId}; return svId >= 1 && svId <= 10;
    case 6: sat = {GnssSystem::Glonass, svId}; return svId >= 1 && svId <= 32;
    case 7: sat = {GnssSystem::Navic, svId}; return svId >= 1 && svId <= 14;
    default: return false;
  }
}

std::string ubxSignalCode(int gnssId, int sigId) {
  switch (gnssId) {
    case 0:  // GPS: L1C/A, L2 CL, L2 CM, L5 I, L5 Q
      switch (sigId) { case 0: return "1C"; case 3: return "2L"; case 4: return "2S"; case 6: return "5I"; case 7: return "5Q"; }
      break;
    case 1: return sigId == 0 ? "1C" : "";  // SBAS L1C/A
    case 2:  // Galileo: E1 C, E1 B, E5a I, E5a Q, E5b I, E5b Q, E6 B, E6 C
      switch (sigId) { case 0: return "1C"; case 1: return "1B"; case 3: return "5I"; case 4: return "5Q"; case 5: return "7I"; case 6: return "7Q"; case 8: return "6B"; case 9: return "6C"; }
      break;
    case 3:  // BeiDou: B1I D1/D2, B2I D1/D2, B3I D1, B1C pilot/data, B2a pilot/data, B3I D2
      switch (sigId) { case 0: case 1: return "2I"; case 2: case 3: return "7I"; case 4: case 10: return "6I"; case 5: return "1P"; case 6: return "1D"; case 7: return "5P"; case 8: return "5D"; }
      break;
    case 5:  // QZSS: L1C/A, L1S, L2 CM, L2 CL, L5 I, L5 Q
      switch (sigId) { case 0: return "1C"; case 1: return "1Z"; case 4: return "2S"; case 5: return "2L"; case 8: return "5I"; case 9: return "5Q"; }
      break;
    case 6:  // GLONASS: L1 OF, L2 OF
      switch (sigId) { case 0: return "1C"; case 2: return "2C"; }
      break;
    case 7: return sigId == 0 ? "5A" : "";  // NavIC L5 A
  }
  return "";
}

bool UbxRawxDecoder::decode(const std::vector<std::uint8_t>& payload, ObservationEpoch& epoch, std::string& problem) {
  if (payload.size() < kHeaderBytes) {
    problem = "RXM-RAWX of " + std::to_string(payload.size()) + " bytes, shorter than its 16-byte header";
    return false;
  }
  const std::uint8_t* p = payload.data();
  const double rcvTow = detail::r8(p);
  const int week = detail::u2(p + 8);
  const int numMeas = p[11];
  if (payload.size() != kHeaderBytes + kMeasurementBytes * static_cast<std::size_t>(numMeas)) {
    problem = "RXM-RAWX of " + std::to_string(payload.size()) + " bytes for " + std::to_string(numMeas) +
              " measurements (expected " + std::to_string(kHeaderBytes + kMeasurementBytes * numMeas) + ")";
    return false;
  }
  if (week == 0 || !(rcvTow >= 0.0 && rcvTow < 604800.0)) {
    problem = "RXM-RAWX without a valid GPS week and time of week (receiver time not yet set)";
    return false;
  }
  epoch = ObservationEpoch{};
  epoch.time = GpsTime::fromWeekSow(week, rcvTow);
  for (int i = 0; i < numMeas; ++i) {
    const std::uint8_t* m = p + kHeaderBytes + kMeasurementBytes * static_cast<std::size_t>(i);
    const double prMes = detail::r8(m), cpMes = detail::r8(m + 8);
    const double doMes = detail::r4(m + 16);
    const int gnssId = m[20], svId = m[21], sigId = m[22], freqId = m[23];
    const int lockMs = detail::u2(m + 24);
    const int cn0 = m[26];
    const int cpStdIndex = m[28] & 0x0F;
    const int trkStat = m[30];
    SatId sat;
    const std::string suffix = ubxSignalCode(gnssId, sigId);
    if (!ubxSatellite(gnssId, svId, sat) || suffix.empty()) {
      ++dropped_;
      continue;
    }
    if (sat.system == GnssSystem::Glonass) glonassChannels_[sat.prn] = freqId - 7;

    // Lock and half-cycle state of this signal (see the header comment).
    const bool halfValid = trkStat & 0x04, halfSubtracted = trkStat & 0x08;
    const auto [it, firstSeen] = locks_.try_emplace({sat, suffix});
    LockState& lock = it->second;
    const double lockSeconds = lockMs * 1e-3;
    const bool slip = lockMs == 0 || lockSeconds < lock.lockSeconds || halfSubtracted != lock.halfCycleSubtracted;
    lock.lockSeconds = lockSeconds;
    lock.halfCycleSubtracted = halfSubtracted;

    SatelliteObservation* obs = nullptr;
    for (auto& s : epoch.satellites)
      if (s.sat == sat) obs = &s;
    if (!obs) {
      epoch.satellites.push_back(SatelliteObservation{sat, {}});
      obs = &epoch.satellites.back();
    }
    // RINEX leaves zero values blank; so do we (a zero Doppler or C/N0 is "not measured"). A
    // value RINEX cannot print (not finite, or 1e9 and more, which convbin blanks) is dropped.
    if ((trkStat & 0x01) && prMes != 0.0) {
      if (printable(prMes)) obs->values["C" + suffix].value = prMes;
      else ++droppedValues_;
    }
    bool carrierValid = (trkStat & 0x02) && cpMes != -0.5 && cpMes != 0.0 && cpStdIndex <= kMaxCarrierStdIndex;
    if (carrierValid && !printable(cpMes)) {
      ++droppedValues_;
      carrierValid = false;
    }
    // A slip seen while the carrier is invalid is carried to the next valid carrier; the
    // flag of a signal's first epoch is not (convbin's behaviour: an arc starts there anyway).
    lock.slipPending = lock.slipPending || slip;
    if (carrierValid) {
      ObservationValue& v = obs->values["L" + suffix];
      v.value = cpMes;
      v.lli = static_cast<std::uint8_t>((lock.slipPending || firstSeen ? 1 : 0) | (halfValid ? 0 : 2));
      lock.slipPending = false;
    }
    if (doMes != 0.0) {
      if (printable(doMes)) obs->values["D" + suffix].value = doMes;
      else ++droppedValues_;
    }
    if (cn0 != 0) obs->values["S" + suffix].value = cn0;
  }
  // A satellite none of whose measurements held a value has no line to write.
  epoch.satellites.erase(std::remove_if(epoch.satellites.begin(), epoch.satellites.end(),
                                        [](const SatelliteObservation& s) { return s.values.empty(); }),
                         epoch.satellites.end());
  return true;
}

}  // namespace slipguard::gnss
