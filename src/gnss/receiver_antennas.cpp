#include "slipguard/gnss/receiver_antennas.h"

#include "slipguard/core/frames.h"

namespace slipguard::gnss {

double ReceiverAntenna::rangeCorrection(GnssSystem system, char band, const Eigen::Vector3d& receiver,
                                        const Eigen::Vector3d& satellite, WarningLog& warnings) const {
  if (!antenna_) return 0.0;
  const auto key = std::make_pair(static_cast<char>(system), band);
  auto it = frequencies_.find(key);
  if (it == frequencies_.end()) it = frequencies_.emplace(key, antexFrequencyFor(*antenna_, system, band, warnings)).first;
  if (!it->second) return 0.0;
  const Geodetic g = ecefToGeodetic(receiver);
  const Eigen::Vector3d losEnu = rotationEcefToEnu(g.lat, g.lon) * (satellite - receiver);
  return receiverRangeCorrection(*antenna_, *it->second, losEnu);
}

ReceiverAntenna findReceiverAntenna(const AntexFile& file, const std::string& name, const std::string& role,
                                    WarningLog& warnings) {
  if (name.find_first_not_of(' ') == std::string::npos) {
    warnings.warn(kWarnAntexAntennaMissing,
                  "the " + role + "'s antenna type is blank in its RINEX header: no PCO / PCV applied (give " + role +
                      "_antenna: \"TYPE RADOME\")",
                  file.path());
    return ReceiverAntenna(nullptr, name, role);
  }
  const AntexAntenna* a = file.findReceiver(name, warnings);
  if (!a)
    warnings.warn(kWarnAntexAntennaMissing, "the " + role + "'s antenna '" + name + "' is not in the file: no PCO / PCV applied",
                  file.path());
  return ReceiverAntenna(a, name, role);
}

}  // namespace slipguard::gnss
