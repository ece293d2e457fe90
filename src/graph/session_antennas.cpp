#include "slipguard/graph/session_antennas.h"

#include "slipguard/core/frames.h"

namespace slipguard::graph {

Eigen::Vector3d antennaReferencePoint(const Eigen::Vector3d& marker, const gnss::ObservationHeader& header) {
  const Eigen::Vector3d& hen = header.antennaDeltaHen;
  if (hen.isZero()) return marker;
  const Geodetic g = ecefToGeodetic(marker);
  return marker + rotationEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(hen[1], hen[2], hen[0]);
}

SessionAntennas::SessionAntennas(const io::SolveConfig& config, const gnss::ObservationHeader& rover,
                                 const gnss::ObservationHeader& base, WarningLog& warnings)
    : file_(gnss::AntexFile::read(config.antex)),
      warnings_(warnings),
      rover_(gnss::findReceiverAntenna(file_, config.roverAntenna.empty() ? rover.antennaType : config.roverAntenna,
                                       "rover", warnings)),
      base_(gnss::findReceiverAntenna(file_, config.baseAntenna.empty() ? base.antennaType : config.baseAntenna,
                                      "base", warnings)) {}

void SessionAntennas::apply(gnss::GnssSystem system, const std::vector<char>& bands, const Eigen::Vector3d& roverPosition,
                            const Eigen::Vector3d& roverSat, const Eigen::Vector3d& baseArp,
                            const Eigen::Vector3d& baseSat, SatelliteGeometry& g) const {
  for (const char band : bands) {
    const std::size_t i = static_cast<std::size_t>(band - '0') % g.antennaRange.size();
    g.antennaRange[i] = rover_.rangeCorrection(system, band, roverPosition, roverSat, warnings_) -
                        base_.rangeCorrection(system, band, baseArp, baseSat, warnings_);
  }
}

}  // namespace slipguard::graph
