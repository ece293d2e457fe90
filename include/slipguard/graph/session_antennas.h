#pragma once
// The antennas of a session (config antex:, rover_antenna:, base_antenna:): the ANTEX file read
// once, each end's antenna found by the config's "TYPE RADOME" or its RINEX header's ANT # / TYPE,
// and per satellite and band the rover's phase-centre correction minus the base's
// (SatelliteGeometry::antennaRange, used in the DD model by epoch_factors.cpp). Also the base's
// ARP from its marker and header DELTA H/E/N.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/antex.h"
#include "slipguard/gnss/receiver_antennas.h"
#include "slipguard/gnss/types.h"
#include "slipguard/graph/session_observations.h"
#include "slipguard/io/solve_config.h"

#include <Eigen/Core>

#include <vector>

namespace slipguard::graph {

/// `marker` (ECEF) + an ANTENNA: DELTA H/E/N `deltaHen` (up, east, north at the marker), in ECEF.
Eigen::Vector3d antennaReferencePoint(const Eigen::Vector3d& marker, const Eigen::Vector3d& deltaHen);

/// The inverse: the marker under an ARP `arp` (ECEF) with the offset `deltaHen` (up, east, north
/// in the local level at the ARP; the level frames of marker and ARP differ by < 1e-6 rad per
/// 10 m, 1e-5 mm over a 2 m pole).
Eigen::Vector3d markerOf(const Eigen::Vector3d& arp, const Eigen::Vector3d& deltaHen);

class SessionAntennas {
 public:
  /// Reads config.antex (throws slipguard::Error naming its file and line on bad input) and looks
  /// both antennas up (a missing one: counted warning, no correction at that end).
  SessionAntennas(const io::SolveConfig& config, const gnss::ObservationHeader& rover,
                  const gnss::ObservationHeader& base, WarningLog& warnings);
  SessionAntennas(const SessionAntennas&) = delete;
  SessionAntennas& operator=(const SessionAntennas&) = delete;

  /// Fills g.antennaRange for each of `bands`: rover correction (at `roverPosition` towards
  /// `roverSat`) minus base correction (at `baseArp` towards `baseSat`).
  void apply(gnss::GnssSystem system, const std::vector<char>& bands, const Eigen::Vector3d& roverPosition,
             const Eigen::Vector3d& roverSat, const Eigen::Vector3d& baseArp, const Eigen::Vector3d& baseSat,
             SatelliteGeometry& g) const;

  const gnss::ReceiverAntenna& rover() const { return rover_; }
  const gnss::ReceiverAntenna& base() const { return base_; }

 private:
  gnss::AntexFile file_;
  WarningLog& warnings_;
  gnss::ReceiverAntenna rover_, base_;
};

}  // namespace slipguard::graph
