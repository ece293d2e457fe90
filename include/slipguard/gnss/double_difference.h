#pragma once
// Double differences between a rover and a base epoch: for each system and frequency band,
// one signal and one reference satellite; each other satellite i gives
//   DD_i = (obs_rover,i - obs_base,i) - (obs_rover,ref - obs_base,ref)
// for the code (m), the carrier (cycles, and metres = lambda * cycles) and the Doppler (Hz, and
// range rate in m/s = -lambda * Hz). Receiver clocks cancel in the between-satellite difference,
// satellite clocks and orbits (to first order) in the between-receiver one.
//
// Covariance: each undifferenced observation has the elevation-dependent variance
//   sigma^2(el) = a^2 + b^2 / sin^2(el)     (RTKLIB 2.4.3 manual, E.6 "varerr")
// so a single difference has 2 sigma^2(el_i); with D = [-1 | I] mapping the single differences
// (reference first) to double differences, C = D Sigma D^T = diag(s_i) + s_ref 1 1^T: the DDs
// are correlated through their common reference.
//
// Signals: per (system, band) one carrier code at the rover and one at the base, the pair
// with most common satellites (identical codes preferred); different attributes of one band
// are phase-aligned in RINEX 3.01+ (SYS / PHASE SHIFT), so their DDs are integers too.
// The reference of a (system, band) is the highest satellite when the group is formed and is
// kept while it stays tracked on that signal by both receivers and above the mask, so the
// reference changes only when it has to: that needs state across epochs (DoubleDifferencer).
// Elevations come in from the caller (a map or a callback), so this module does not depend on
// orbit computation.
//
// GLONASS (FDMA): each satellite transmits on its own channel k (L1 = 1602 + 0.5625 k MHz, L2 =
// 1246 + 0.4375 k MHz; GLONASS ICD 5.1 section 3.3.1.4), so a satellite's phase is converted to
// metres with its own wavelength before the between-satellite difference:
//   DD_i = lambda_i (phi_rover,i - phi_base,i) - lambda_ref (phi_rover,ref - phi_base,ref)   (m)
// The SD receiver clock is the same range in metres for every satellite and cancels there; in
// cycles it would not (c dt / lambda_i differs), and the DD of cycles is no integer. Such a set
// has `fdma` set, no common `wavelength`, and its `values` in metres. Channels come from the
// options (navigation file / GLONASS SLOT / FRQ #); a GLONASS satellite without one is left out
// (DoubleDifferenceEpoch::withoutChannel) rather than given a wrong wavelength.
#include "slipguard/gnss/types.h"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

enum class DdObservable { Code, Carrier, Doppler };

struct DoubleDifferenceOptions {
  double elevationMask = 15.0 * 3.14159265358979323846 / 180.0;  // rad
  std::string systems = "GECJ";  // systems to difference
  std::map<int, int> glonassChannels;  // GLONASS slot -> frequency channel k (-7..6; older files up to 13)
  // sigma^2(el) = a^2 + b^2 / sin^2(el) of one undifferenced observation.
  double codeSigmaA = 0.3, codeSigmaB = 0.3;          // m
  double carrierSigmaA = 0.003, carrierSigmaB = 0.003;  // m
  double dopplerSigmaA = 0.05, dopplerSigmaB = 0.05;    // m/s (range rate)
  // s: rover and base epochs further apart are not matched. Unsteered receiver clocks tag
  // epochs milliseconds off the nominal second (geonet_0759_3040: up to 4 ms each way); such
  // epochs are differenced as tagged, so geometry must be computed at each receiver's own
  // reception time (the receiver clock offsets then cancel in the DD).
  double timeTolerance = 0.025;
};

/// The DDs of one observable of one (system, band) group against its reference satellite.
struct DoubleDifferenceSet {
  GnssSystem system = GnssSystem::Gps;
  char band = '1';
  DdObservable observable = DdObservable::Carrier;
  std::string code;      // RINEX 3 code of this observable at the rover: "C1C", "L1C", "D1C"
  std::string baseCode;  // and at the base: the same, or another attribute of the band ("L1X")
  SatId reference;
  bool fdma = false;        // GLONASS: a wavelength per satellite (see the top of this file)
  double wavelength = 0.0;  // m, common to the group; 0 where `fdma`
  double referenceWavelength = 0.0;  // m, the reference satellite's
  std::vector<SatId> sats;  // the non-reference satellites, highest first
  std::vector<double> wavelengths;  // m, of each of `sats` (all `wavelength` unless `fdma`)
  Eigen::VectorXd values;   // code m, carrier cycles, Doppler Hz; where `fdma`: as `metres`
  Eigen::VectorXd metres;   // code m, carrier m, Doppler as range rate m/s (-lambda * Hz)
  Eigen::MatrixXd covariance;        // of `values`
  Eigen::MatrixXd covarianceMetres;  // of `metres`
  std::vector<bool> slipFlag;  // carrier: LLI bit 0 on any of the four phases of that DD

  std::size_t size() const { return sats.size(); }
  /// Index of `sat` in `sats`, or -1.
  int indexOf(const SatId& sat) const;
  /// The wavelength of `sat`, m: `wavelength` unless `fdma`, else the satellite's own (0 for a
  /// satellite not in the set).
  double wavelengthOf(const SatId& sat) const;
};

struct DoubleDifferenceEpoch {
  GpsTime time;  // the rover's epoch time
  std::vector<DoubleDifferenceSet> sets;
  std::vector<SatId> withoutChannel;  // GLONASS satellites left out: frequency channel unknown
  const DoubleDifferenceSet* find(GnssSystem system, char band, DdObservable observable) const;
};

/// Elevation (rad) of a satellite, nullopt where unknown (the satellite is then left out).
using ElevationFunction = std::function<std::optional<double>(const SatId&)>;

/// sigma^2(el) = a^2 + b^2 / sin^2(el).
double elevationVariance(double a, double b, double elevation);

/// C = D Sigma D^T for single-difference variances `sdVariances` with the reference's first.
Eigen::MatrixXd doubleDifferenceCovariance(const Eigen::VectorXd& sdVariances);

class DoubleDifferencer {
 public:
  explicit DoubleDifferencer(DoubleDifferenceOptions options = {});

  /// The DDs of a rover and a base epoch; nullopt if their times differ by more than the
  /// tolerance. Groups with fewer than two usable satellites are left out.
  std::optional<DoubleDifferenceEpoch> process(const ObservationEpoch& rover, const ObservationEpoch& base,
                                               const ElevationFunction& elevation);
  std::optional<DoubleDifferenceEpoch> process(const ObservationEpoch& rover, const ObservationEpoch& base,
                                               const std::map<SatId, double>& elevations);

  /// Current reference satellite and rover carrier code of a (system, band), if the group exists.
  std::optional<std::pair<SatId, std::string>> reference(GnssSystem system, char band) const;
  const DoubleDifferenceOptions& options() const { return options_; }
  /// Forgets the references (a new, independent data set).
  void reset() { groups_.clear(); }

 private:
  struct GroupState {
    SatId reference;
    std::pair<std::string, std::string> carrierCodes;  // rover, base
  };
  DoubleDifferenceOptions options_;
  std::map<std::pair<char, char>, GroupState> groups_;
};

}  // namespace slipguard::gnss
