#pragma once
// How long a carrier was missing before it came back: `slipguard evaluate --rover` scores
// re-acquired ambiguities by outage length, which slips_truth.csv does not carry.
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

class CarrierOutages {
 public:
  /// The epochs at which each satellite has each carrier (a value other than 0.000).
  /// `interval` is the epoch spacing in s; 0: the header's INTERVAL, else the median spacing.
  CarrierOutages(const std::vector<ObservationEpoch>& epochs, double interval = 0.0);
  /// Reads the epochs from a RINEX observation file; throws slipguard::Error if it cannot.
  explicit CarrierOutages(const std::string& obsPath);

  /// Seconds without `signal` of `sat` before it was back at `time`: the time since its previous
  /// epoch with that carrier, less one epoch interval (at 1 Hz, seen at 199 s and again at 202 s
  /// is a 2 s outage). nullopt if it is not there at `time` (within 1 ms) or never before.
  std::optional<double> before(const std::string& sat, const std::string& signal, const GpsTime& time) const;
  double interval() const { return interval_; }

 private:
  void index(const std::vector<ObservationEpoch>& epochs, double interval);

  std::map<std::pair<std::string, std::string>, std::vector<GpsTime>> seen_;
  double interval_ = 0.0;
};

}  // namespace slipguard::gnss
