#pragma once
// True DD integer ambiguities of real data from known positions (`slipguard evaluate
// --ambiguities-truth-from`): on a short baseline between two surveyed points, the DD carrier
// minus the DD geometric range (broadcast orbits at each receiver's transmit time; the
// satellite clocks cancel in the single difference, the receiver clocks and phase offsets in the
// double difference, the atmosphere over a few km to millimetres) is the DD integer plus noise
// and multipath. Its median over the epochs two arcs share, rounded where it lies within
// `maxFraction` (0.1 cycle) of an integer, is taken as the truth; elsewhere the DD is unknown.
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/types.h"
#include "slipguard/io/ambiguity_scoring.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace slipguard::gnss {

/// Single-differenced (rover - base) carrier minus range, in cycles, of every satellite and pair
/// of carrier codes at every epoch both receivers observe, from known antenna positions.
class KnownPositionCarrierTruth {
 public:
  KnownPositionCarrierTruth(const std::vector<ObservationEpoch>& rover, const std::vector<ObservationEpoch>& base,
                            const EphemerisStore& ephemerides, const Eigen::Vector3d& roverPosition,
                            const Eigen::Vector3d& basePosition);

  /// SD carrier minus range of `sat` (rover code, base code) at the epoch tagged t, if observed.
  std::optional<double> singleDifference(const SatId& sat, const std::string& roverCode, const std::string& baseCode,
                                         const GpsTime& t) const;
  /// The DD integer of (sat, ref) over [from, to] (median of the epochs where both are observed),
  /// nullopt where no epoch has both or the median is more than maxFraction from an integer.
  std::optional<long> ddInteger(const SatId& sat, const std::string& roverCode, const std::string& baseCode,
                                const SatId& ref, const std::string& refRoverCode, const std::string& refBaseCode,
                                const GpsTime& from, const GpsTime& to, double maxFraction = 0.1) const;
  /// As ddInteger, with the DD's median (cycles) and its epoch count.
  std::optional<double> ddMedian(const SatId& sat, const std::string& roverCode, const std::string& baseCode,
                                 const SatId& ref, const std::string& refRoverCode, const std::string& refBaseCode,
                                 const GpsTime& from, const GpsTime& to, std::size_t* epochs = nullptr) const;
  std::size_t epochs() const { return epochs_.size(); }

 private:
  struct Satellite {
    double rangeSdMetres = 0;                        // rover range - base range
    std::map<std::string, double> roverPhase, basePhase;  // cycles, by carrier code
  };
  struct Epoch {
    GpsTime time;
    std::map<SatId, Satellite> satellites;
  };
  std::vector<Epoch> epochs_;  // in time order
};

/// The DD truth of ambiguities.csv's fixed DDs from known positions: each DD over the epochs its
/// arc and reference share, up to the first slip decision after either arc's start (an arc's
/// integer is the one at its start; slips.csv's repairs shift what follows). It refers to
/// `truth`, which must outlive it.
io::DdTruth knownPositionDdTruth(const KnownPositionCarrierTruth& truth, const std::vector<io::SlipDecision>& decisions,
                                 double maxFraction = 0.1);

}  // namespace slipguard::gnss
