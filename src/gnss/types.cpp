#include "slipguard/gnss/types.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"

#include <cctype>
#include <cstdio>

namespace slipguard::gnss {

bool isSystemChar(char c) {
  switch (c) {
    case 'G': case 'R': case 'E': case 'C': case 'J': case 'S': case 'I':
      return true;
    default:
      return false;
  }
}

SatId SatId::parse(const std::string& text) {
  if (text.size() != 3 || !isSystemChar(text[0]) || !std::isdigit(static_cast<unsigned char>(text[1])) ||
      !std::isdigit(static_cast<unsigned char>(text[2])))
    throw Error("expected a satellite id like G05, got '" + text + "'");
  SatId id;
  id.system = static_cast<GnssSystem>(text[0]);
  id.prn = (text[1] - '0') * 10 + (text[2] - '0');
  return id;
}

std::string SatId::toString() const {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "%c%02d", systemChar(), prn % 100);
  return buffer;
}

const ObservationValue* SatelliteObservation::find(const std::string& code) const {
  const auto it = values.find(code);
  return it != values.end() && it->second.valid() ? &it->second : nullptr;
}

const SatelliteObservation* ObservationEpoch::find(const SatId& sat) const {
  for (const auto& s : satellites)
    if (s.sat == sat) return &s;
  return nullptr;
}

double carrierFrequency(GnssSystem system, const std::string& code, int glonassChannel) {
  using namespace constants;
  if (code.size() < 2) return 0.0;
  const char band = code[1];
  switch (system) {
    case GnssSystem::Gps:
    case GnssSystem::Qzss:
    case GnssSystem::Sbas:
      if (band == '1') return kFreqL1;
      if (band == '2') return kFreqL2;
      if (band == '5') return kFreqL5;
      if (band == '6' && system == GnssSystem::Qzss) return kFreqE6;
      return 0.0;
    case GnssSystem::Galileo:
      if (band == '1') return kFreqL1;
      if (band == '5') return kFreqL5;
      if (band == '7') return kFreqE5b;
      if (band == '8') return kFreqE5;
      if (band == '6') return kFreqE6;
      return 0.0;
    case GnssSystem::Beidou:
      if (band == '2') return kFreqB1I;  // RINEX 3.02+: B1I is band 2
      if (band == '1') return kFreqL1;   // B1C (RINEX 3.04); B1I in RINEX 3.02 files is also '1' rarely
      if (band == '7') return kFreqE5b;  // B2I / B2b
      if (band == '5') return kFreqL5;   // B2a
      if (band == '6') return kFreqB3I;  // B3I
      if (band == '8') return kFreqE5;   // B2a+b
      return 0.0;
    case GnssSystem::Glonass:
      if (band == '1') return kFreqGlonassG1 + glonassChannel * kFreqGlonassG1Step;
      if (band == '2') return kFreqGlonassG2 + glonassChannel * kFreqGlonassG2Step;
      if (band == '3') return kFreqGlonassG3;
      return 0.0;
    case GnssSystem::Navic:
      if (band == '5') return kFreqL5;
      return 0.0;
  }
  return 0.0;
}

double carrierWavelength(GnssSystem system, const std::string& code, int glonassChannel) {
  const double f = carrierFrequency(system, code, glonassChannel);
  return f > 0.0 ? constants::kSpeedOfLight / f : 0.0;
}

bool isFrequencyDivision(GnssSystem system, const std::string& code) {
  return system == GnssSystem::Glonass && code.size() >= 2 && (code[1] == '1' || code[1] == '2');
}

}  // namespace slipguard::gnss
