#include "slipguard/gnss/double_difference.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace slipguard::gnss {

int DoubleDifferenceSet::indexOf(const SatId& sat) const {
  const auto it = std::find(sats.begin(), sats.end(), sat);
  return it == sats.end() ? -1 : static_cast<int>(it - sats.begin());
}

double DoubleDifferenceSet::wavelengthOf(const SatId& sat) const {
  if (!fdma) return wavelength;
  if (sat == reference) return referenceWavelength;
  const int i = indexOf(sat);
  return i >= 0 && static_cast<std::size_t>(i) < wavelengths.size() ? wavelengths[static_cast<std::size_t>(i)] : 0.0;
}

const DoubleDifferenceSet* DoubleDifferenceEpoch::find(GnssSystem system, char band, DdObservable observable) const {
  for (const auto& s : sets)
    if (s.system == system && s.band == band && s.observable == observable) return &s;
  return nullptr;
}

double elevationVariance(double a, double b, double elevation) {
  const double s = std::sin(elevation);
  return a * a + b * b / (s * s);
}

Eigen::MatrixXd doubleDifferenceCovariance(const Eigen::VectorXd& sdVariances) {
  const Eigen::Index n = sdVariances.size() - 1;
  Eigen::MatrixXd D(n, n + 1);
  D.setZero();
  D.col(0).setConstant(-1.0);
  D.rightCols(n).setIdentity();
  return D * sdVariances.asDiagonal() * D.transpose();
}

DoubleDifferencer::DoubleDifferencer(DoubleDifferenceOptions options) : options_(std::move(options)) {}

std::optional<std::pair<SatId, std::string>> DoubleDifferencer::reference(GnssSystem system, char band) const {
  const auto it = groups_.find({static_cast<char>(system), band});
  if (it == groups_.end()) return std::nullopt;
  return std::make_pair(it->second.reference, it->second.carrierCodes.first);
}

std::optional<DoubleDifferenceEpoch> DoubleDifferencer::process(const ObservationEpoch& rover,
                                                                const ObservationEpoch& base,
                                                                const std::map<SatId, double>& elevations) {
  return process(rover, base, [&](const SatId& sat) -> std::optional<double> {
    const auto it = elevations.find(sat);
    if (it == elevations.end()) return std::nullopt;
    return it->second;
  });
}

namespace {

struct Candidate {
  const SatelliteObservation* rover;
  const SatelliteObservation* base;
  double elevation;
  int glonassChannel;  // 0 outside GLONASS
};

// The channel of a GLONASS satellite, nullopt where unknown or out of range: -7..6 today (GLONASS
// ICD 5.1 section 3.3.1.4), up to 13 in older files (the range the navigation reader accepts).
std::optional<int> glonassChannelOf(const SatId& sat, const std::map<int, int>& channels) {
  const auto it = channels.find(sat.prn);
  if (it == channels.end() || it->second < -7 || it->second > 13) return std::nullopt;
  return it->second;
}

// Rover and base codes of one observable (e.g. "L1C" at the rover, "L1X" at the base).
using CodePair = std::pair<std::string, std::string>;

// The single difference rover - base, or nullopt if either lacks its code.
std::optional<double> singleDifference(const Candidate& c, const CodePair& codes) {
  const auto* r = c.rover->find(codes.first);
  const auto* b = c.base->find(codes.second);
  if (!r || !b) return std::nullopt;
  return r->value - b->value;
}

bool slipped(const Candidate& c, const CodePair& codes) {
  return (c.rover->find(codes.first)->lli & 1) || (c.base->find(codes.second)->lli & 1);
}

// The code pair of another observable type ('C', 'D') with the carrier pair's attributes.
CodePair withType(const CodePair& carrier, char type) {
  return {type + carrier.first.substr(1), type + carrier.second.substr(1)};
}

}  // namespace

std::optional<DoubleDifferenceEpoch> DoubleDifferencer::process(const ObservationEpoch& rover,
                                                                const ObservationEpoch& base,
                                                                const ElevationFunction& elevation) {
  if (std::fabs(rover.time - base.time) > options_.timeTolerance) return std::nullopt;
  DoubleDifferenceEpoch out;
  out.time = rover.time;

  // Satellites seen by both receivers, in a differenced system, above the mask.
  std::map<SatId, Candidate> common;
  for (const auto& r : rover.satellites) {
    const char system = r.sat.systemChar();
    if (options_.systems.find(system) == std::string::npos) continue;
    const auto* b = base.find(r.sat);
    if (!b) continue;
    const auto el = elevation(r.sat);
    if (!el || !(*el >= options_.elevationMask)) continue;
    int channel = 0;
    if (r.sat.system == GnssSystem::Glonass) {
      const auto k = glonassChannelOf(r.sat, options_.glonassChannels);
      if (!k) {
        out.withoutChannel.push_back(r.sat);  // no wavelength: left out, never a wrong one
        continue;
      }
      channel = *k;
    }
    common.emplace(r.sat, Candidate{&r, b, *el, channel});
  }

  // Carrier code pairs (rover, base) per (system, band) with the satellites that have them.
  // Pairs of different attributes in one band (a Septentrio rover's L1C against a Trimble
  // base's L1X) are formed too: RINEX 3.01+ aligns the phases of one band (SYS / PHASE SHIFT),
  // so their DDs are still integers.
  std::map<std::pair<char, char>, std::map<CodePair, std::vector<SatId>>> bands;
  for (const auto& [sat, c] : common)
    for (const auto& [rc, rv] : c.rover->values) {
      if (rc.size() != 3 || rc[0] != 'L' || !rv.valid() || carrierWavelength(sat.system, rc, c.glonassChannel) <= 0.0)
        continue;
      for (const auto& [bc, bv] : c.base->values)
        if (bc.size() == 3 && bc[0] == 'L' && bc[1] == rc[1] && bv.valid())
          bands[{sat.systemChar(), rc[1]}][{rc, bc}].push_back(sat);
    }

  for (auto& [key, pairs] : bands) {
    // One pair per band (two signals of one band on one satellite are not independent): the
    // one with most satellites, identical codes first on a tie; the current one is kept unless
    // another has strictly more.
    auto state = groups_.find(key);
    CodePair chosen;
    std::size_t best = 0;
    for (const auto& [codes, sats] : pairs)
      if (sats.size() > best || (sats.size() == best && codes.first == codes.second && chosen.first != chosen.second))
        best = sats.size(), chosen = codes;
    if (state != groups_.end()) {
      const auto current = pairs.find(state->second.carrierCodes);
      if (current != pairs.end() && current->second.size() >= best) chosen = current->first;
    }
    std::vector<SatId> sats = pairs[chosen];
    if (sats.size() < 2) {
      if (state != groups_.end() && std::find(sats.begin(), sats.end(), state->second.reference) == sats.end())
        groups_.erase(state);
      continue;
    }
    std::sort(sats.begin(), sats.end(),
              [&](const SatId& a, const SatId& b) { return common.at(a).elevation > common.at(b).elevation; });
    // Reference: kept while usable, else the highest satellite.
    SatId ref = sats.front();
    if (state != groups_.end() && std::find(sats.begin(), sats.end(), state->second.reference) != sats.end())
      ref = state->second.reference;
    groups_[key] = GroupState{ref, chosen};

    const GnssSystem system = static_cast<GnssSystem>(key.first);
    const Candidate& refCandidate = common.at(ref);
    // FDMA (GLONASS G1, G2): a wavelength per satellite, from its channel; else one for the group.
    const bool fdma = isFrequencyDivision(system, chosen.first);
    auto lambdaOf = [&](const Candidate& c) { return carrierWavelength(system, chosen.first, c.glonassChannel); };
    const double lambda = fdma ? 0.0 : lambdaOf(refCandidate);
    for (DdObservable observable : {DdObservable::Code, DdObservable::Carrier, DdObservable::Doppler}) {
      DoubleDifferenceSet set;
      set.system = system;
      set.band = key.second;
      set.observable = observable;
      const CodePair codes =
          withType(chosen, observable == DdObservable::Code ? 'C' : observable == DdObservable::Carrier ? 'L' : 'D');
      set.code = codes.first;
      set.baseCode = codes.second;
      set.reference = ref;
      set.fdma = fdma;
      set.wavelength = lambda;
      set.referenceWavelength = lambdaOf(refCandidate);
      const auto refSd = singleDifference(refCandidate, codes);
      if (!refSd) continue;
      double a = options_.carrierSigmaA, b = options_.carrierSigmaB;
      if (observable == DdObservable::Code) a = options_.codeSigmaA, b = options_.codeSigmaB;
      if (observable == DdObservable::Doppler) a = options_.dopplerSigmaA, b = options_.dopplerSigmaB;
      // Native units to metres: code m; carrier cycles * lambda; Doppler Hz * -lambda (m/s).
      auto toMetres = [&](double wavelength) {
        return observable == DdObservable::Code ? 1.0 : (observable == DdObservable::Carrier ? wavelength : -wavelength);
      };
      // Single-difference variances in metres (m/s), reference first.
      std::vector<double> sdVar{2.0 * elevationVariance(a, b, refCandidate.elevation)};
      std::vector<double> values;
      for (const auto& sat : sats) {
        if (sat == ref) continue;
        const Candidate& c = common.at(sat);
        const auto sd = singleDifference(c, codes);
        if (!sd) continue;
        set.sats.push_back(sat);
        set.wavelengths.push_back(lambdaOf(c));
        // FDMA: each SD to metres with its own wavelength first (the receiver clock cancels in metres).
        values.push_back(fdma ? toMetres(set.wavelengths.back()) * *sd - toMetres(set.referenceWavelength) * *refSd
                              : *sd - *refSd);
        sdVar.push_back(2.0 * elevationVariance(a, b, c.elevation));
        if (observable == DdObservable::Carrier) set.slipFlag.push_back(slipped(c, codes) || slipped(refCandidate, codes));
      }
      if (set.sats.empty()) continue;
      set.values = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
      set.covarianceMetres = doubleDifferenceCovariance(
          Eigen::Map<Eigen::VectorXd>(sdVar.data(), static_cast<Eigen::Index>(sdVar.size())));
      const double scale = fdma ? 1.0 : toMetres(lambda);
      set.metres = set.values * scale;
      set.covariance = set.covarianceMetres / (scale * scale);
      out.sets.push_back(std::move(set));
    }
  }
  // Groups not seen this epoch lose their reference.
  for (auto it = groups_.begin(); it != groups_.end();)
    it = bands.count(it->first) ? std::next(it) : groups_.erase(it);
  return out;
}

}  // namespace slipguard::gnss
