#pragma once
// The receiver antennas of a rover-base session, from an ANTEX file (gnss/antex.h): each end's
// antenna looked up once by its "TYPE RADOME" (the RINEX header's ANT # / TYPE or the config's
// override), and the range its phase centre adds along a line of sight, per band. An antenna
// not in the file is a counted warning (kWarnAntexAntennaMissing) and that end gets no
// correction; a frequency missing for a system falls back to the nearest GPS one (a counted
// warning once per antenna and band).
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/antex.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <utility>

namespace slipguard::gnss {

class ReceiverAntenna {
 public:
  /// `name`: "TYPE RADOME"; `role`: "rover" / "base" (for messages). `antenna` may be null (none).
  ReceiverAntenna(const AntexAntenna* antenna, std::string name, std::string role)
      : antenna_(antenna), name_(std::move(name)), role_(std::move(role)) {}

  /// The range (m) the antenna at `receiver` (ECEF) adds towards `satellite` (ECEF) on `band` of
  /// `system`: -PCO . e + PCV (antex.h); 0 where the antenna or every usable frequency is missing.
  double rangeCorrection(GnssSystem system, char band, const Eigen::Vector3d& receiver,
                         const Eigen::Vector3d& satellite, WarningLog& warnings) const;

  bool found() const { return antenna_ != nullptr; }
  const AntexAntenna* antenna() const { return antenna_; }
  const std::string& name() const { return name_; }  // as asked for
  const std::string& role() const { return role_; }

 private:
  const AntexAntenna* antenna_;
  std::string name_, role_;
  mutable std::map<std::pair<char, char>, const AntexFrequency*> frequencies_;  // (system, band), resolved once
};

/// Looks `name` up in `file` for `role`; a blank name (an empty ANT # / TYPE) or one not in the
/// file is a counted kWarnAntexAntennaMissing naming the file.
ReceiverAntenna findReceiverAntenna(const AntexFile& file, const std::string& name, const std::string& role,
                                    WarningLog& warnings);

}  // namespace slipguard::gnss
