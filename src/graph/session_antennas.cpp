#include "slipguard/graph/session_antennas.h"

#include "slipguard/core/frames.h"

namespace slipguard::graph {

namespace {
Eigen::Vector3d enuToEcefOffset(const Eigen::Vector3d& at, const Eigen::Vector3d& hen) {
  const Geodetic g = ecefToGeodetic(at);
  return rotationEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(hen[1], hen[2], hen[0]);
}
}  // namespace

Eigen::Vector3d antennaReferencePoint(const Eigen::Vector3d& marker, const Eigen::Vector3d& deltaHen) {
  return deltaHen.isZero() ? marker : Eigen::Vector3d(marker + enuToEcefOffset(marker, deltaHen));
}

Eigen::Vector3d markerOf(const Eigen::Vector3d& arp, const Eigen::Vector3d& deltaHen) {
  return deltaHen.isZero() ? arp : Eigen::Vector3d(arp - enuToEcefOffset(arp, deltaHen));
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
