#pragma once
// ANTEX 1.4 antenna phase-centre files (Rothacher and Schmid, "ANTEX: The Antenna Exchange
// Format, Version 1.4", 2010): every antenna block (section 5, START OF ANTENNA ... END OF
// ANTENNA), receiver and satellite, with each frequency's phase-centre offset (NORTH / EAST /
// UP, mm) and variations (the NOAZI row and the azimuth-dependent rows, mm).
//
// Sign convention (section 3, receiver antenna):
//   mean phase centre = ARP + PCO (north, east, up)
//   observed distance = geometric distance to the mean phase centre + PCV(zenith, azimuth)
// so with e the unit line of sight from the receiver to the satellite (ENU), to first order
//   observed distance = geometric distance to the ARP - PCO . e + PCV,
// and receiverRangeCorrection() returns the range the ARP's model gains: -PCO . e + PCV.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/types.h"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// Warning categories.
inline constexpr const char* kWarnAntexRadomeFallback = "antex_radome_fallback";
inline constexpr const char* kWarnAntexFrequencyFallback = "antex_frequency_fallback";
inline constexpr const char* kWarnAntexAntennaMissing = "antex_antenna_missing";

/// One frequency of one antenna (START OF FREQUENCY ... END OF FREQUENCY).
struct AntexFrequency {
  std::string code;  // "G01", "E05", ...
  Eigen::Vector3d pcoNeu = Eigen::Vector3d::Zero();  // m: north, east, up (the file's order)
  std::vector<double> noAzimuth;                     // m, PCV at ZEN1, ZEN1 + DZEN, ..., ZEN2
  std::vector<std::vector<double>> byAzimuth;        // m, rows at azimuth 0, DAZI, ..., 360 (empty if DAZI = 0)
};

/// One antenna block.
struct AntexAntenna {
  std::string type;     // antenna type, columns 1-16 of TYPE / SERIAL NO (trimmed)
  std::string radome;   // columns 17-20 (trimmed; "NONE" where blank)
  std::string serial;   // columns 21-40: blank for a receiver type calibration, "G01" for a satellite
  bool satellite = false;
  long line = 0;        // of START OF ANTENNA
  double dAzimuthDeg = 0, zen1Deg = 0, zen2Deg = 90, dZenDeg = 5;
  std::vector<AntexFrequency> frequencies;

  const AntexFrequency* find(const std::string& code) const;
  /// "TYPE RADOME".
  std::string name() const { return type + " " + radome; }
};

/// The PCV (m) of one frequency at zenith angle `zenithDeg` and azimuth `azimuthDeg` (clockwise
/// from north): linear in zenith (held at the last row beyond ZEN2), linear in azimuth between
/// the azimuth rows; the NOAZI row where the antenna has none (DAZI = 0).
double antexPcv(const AntexAntenna& antenna, const AntexFrequency& frequency, double zenithDeg, double azimuthDeg);

class AntexFile {
 public:
  /// Reads a whole file; throws slipguard::Error naming the file and line on a truncated block,
  /// a missing END OF HEADER, a bad number or a row of the wrong length.
  static AntexFile read(const std::string& path);
  /// The same from text (`name` is used in messages).
  static AntexFile parse(const std::string& text, const std::string& name);

  const std::vector<AntexAntenna>& antennas() const { return antennas_; }
  std::size_t receiverCount() const;
  std::size_t satelliteCount() const;

  /// The receiver antenna named "TYPE RADOME" (whitespace between them; a missing radome means
  /// NONE; the 20-character RINEX field works as is): the exact type and radome, else the type with
  /// radome NONE (a counted kWarnAntexRadomeFallback), else nullptr (the caller warns).
  const AntexAntenna* findReceiver(const std::string& typeAndRadome, WarningLog& warnings) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<AntexAntenna> antennas_;
};

/// Splits "TYPE RADOME" into its type and radome ("NONE" when absent).
void splitAntennaName(const std::string& typeAndRadome, std::string& type, std::string& radome);

/// The frequency of `antenna` that a signal of `system` on RINEX band `band` ('1', '2', '5',
/// '7', ...) uses: the system's own (ANTEX code = system letter + band number, section 5 / the
/// frequency codes), else the GPS frequency nearest in carrier frequency (a counted
/// kWarnAntexFrequencyFallback at each call: resolve once per antenna and band), else nullptr.
const AntexFrequency* antexFrequencyFor(const AntexAntenna& antenna, GnssSystem system, char band,
                                        WarningLog& warnings);

/// The range (m) a receiver antenna adds to the geometric range from its ARP along the unit line
/// of sight `losEnu` (receiver to satellite, ENU; need not be normalised): -PCO . e + PCV(zenith,
/// azimuth) (section 3).
double receiverRangeCorrection(const AntexAntenna& antenna, const AntexFrequency& frequency,
                               const Eigen::Vector3d& losEnu);

}  // namespace slipguard::gnss
