#pragma once
// Satellite ids and observations, shared by the RINEX readers and writers, SPP, double
// differencing and the smoother. Satellites are named as in RINEX 3 ("G05", "E11", "C23",
// "J02", "R07"); signals by their RINEX 3 observation codes ("L1C", "C2W", "D5Q", "S1C").
#include "slipguard/core/time.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace slipguard::gnss {

enum class GnssSystem : char {
  Gps = 'G',
  Glonass = 'R',
  Galileo = 'E',
  Beidou = 'C',
  Qzss = 'J',
  Sbas = 'S',
  Navic = 'I',
};

/// True for the characters RINEX 3 uses for a system (G R E C J S I).
bool isSystemChar(char c);

struct SatId {
  GnssSystem system = GnssSystem::Gps;
  int prn = 0;

  /// "G05"; throws slipguard::Error on anything else.
  static SatId parse(const std::string& text);
  std::string toString() const;
  char systemChar() const { return static_cast<char>(system); }

  bool operator==(const SatId& o) const { return system == o.system && prn == o.prn; }
  bool operator!=(const SatId& o) const { return !(*this == o); }
  bool operator<(const SatId& o) const {
    return system != o.system ? static_cast<char>(system) < static_cast<char>(o.system) : prn < o.prn;
  }
};

/// One observable of one satellite in one epoch. `value` is NaN where the file left it blank.
/// Units as in RINEX: code in metres, carrier in cycles, Doppler in Hz, signal strength dB-Hz.
struct ObservationValue {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::uint8_t lli = 0;  // loss-of-lock indicator bits (bit 0: possible slip; bit 1: half cycle)
  std::uint8_t ssi = 0;  // signal strength indicator 1..9, 0 unknown
  bool valid() const { return std::isfinite(value); }
};

/// All observables of one satellite in one epoch, keyed by RINEX 3 code ("C1C", "L1C", ...).
struct SatelliteObservation {
  SatId sat;
  std::map<std::string, ObservationValue> values;

  /// The value for `code`, or nullptr if absent or blank.
  const ObservationValue* find(const std::string& code) const;
};

/// One epoch of a RINEX observation file.
struct ObservationEpoch {
  GpsTime time;           // receiver time of the epoch, in GPST
  int flag = 0;           // 0 ok, 1 power failure since previous epoch, 6 cycle-slip record
  double receiverClockOffset = 0.0;  // s, when the file gives it (0 otherwise)
  std::vector<SatelliteObservation> satellites;

  const SatelliteObservation* find(const SatId& sat) const;
};

/// The header fields of a RINEX observation file that slipguard uses.
struct ObservationHeader {
  double version = 0.0;
  char fileSystem = 'M';  // 'G', 'R', 'E', 'C', 'J', or 'M' for mixed
  std::string markerName;
  std::string receiverType;
  std::string antennaType;
  Eigen::Vector3d approxPosition = Eigen::Vector3d::Zero();  // ECEF m (zero when absent)
  Eigen::Vector3d antennaDeltaHen = Eigen::Vector3d::Zero();  // height, east, north (m)
  double interval = 0.0;                                      // s (0 when absent)
  GpsTime firstObservation;
  /// Observation codes per system, in file order, as RINEX 3 codes (RINEX 2 codes mapped).
  std::map<char, std::vector<std::string>> types;
  /// GLONASS frequency channel numbers from GLONASS SLOT / FRQ #, by slot.
  std::map<int, int> glonassChannels;
  /// Signals whose phase the header says is shifted (SYS / PHASE SHIFT): system letter + code
  /// ("GL2X") -> cycles; only entries with a value (a blank correction is not listed).
  std::map<std::string, double> phaseShifts;
};

/// Carrier frequency of a signal (Hz) from its RINEX 3 code's band digit, e.g. 'L1C' of a GPS
/// satellite -> 1575.42 MHz. GLONASS FDMA bands need the channel number `glonassChannel`.
/// Returns 0 for an unknown combination.
double carrierFrequency(GnssSystem system, const std::string& code, int glonassChannel = 0);
/// Wavelength in metres (0 where the frequency is unknown).
double carrierWavelength(GnssSystem system, const std::string& code, int glonassChannel = 0);
/// True for the FDMA signals (GLONASS G1 and G2: a frequency per satellite); their double
/// differences of cycles are not integers.
bool isFrequencyDivision(GnssSystem system, const std::string& code);

}  // namespace slipguard::gnss
