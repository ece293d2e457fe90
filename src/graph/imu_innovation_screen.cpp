#include "slipguard/graph/imu_innovation_screen.h"

#include "factors/satellite_range.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/rotations.h"
#include "slipguard/core/statistics.h"
#include "slipguard/ins/preintegration.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace slipguard::graph {
namespace {

using Key = std::pair<gnss::SatId, std::string>;  // satellite, rover carrier code

// The arc of every carrier at every epoch, from the carrier factors (references included).
std::vector<std::map<Key, int>> arcsByEpoch(const SessionProblem& problem) {
  std::vector<std::map<Key, int>> out(problem.states().size());
  for (const auto& f : problem.factors()) {
    if (f.kind != FactorKind::Carrier) continue;
    auto& arcs = out[static_cast<std::size_t>(f.epoch)];
    arcs[{f.sat, f.signal}] = f.arc;
    arcs[{f.ref, f.signal}] = f.refArc;
  }
  return out;
}

// The antenna at j (solved) and at k (predicted from the solved state at j by the IMU alone),
// with the covariance of the prediction from the preintegration noise: position only, and
// position with the attitude through the lever arm.
struct AntennaPrediction {
  Eigen::Vector3d atJ, atK;
  Eigen::Matrix3d positionCovariance, fullCovariance;
};

AntennaPrediction predictAntenna(const SessionProblem& problem, int j, int k) {
  const ImuSession& imu = *problem.imuSession();
  const NavState& s = problem.states()[static_cast<std::size_t>(j)];
  const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(s.position);
  const Eigen::Vector3d v = Eigen::Map<const Eigen::Vector3d>(s.velocity);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(s.attitude)).normalized();
  const ins::ImuBias bias = Eigen::Map<const ins::ImuBias>(s.bias);
  const GpsTime tk = problem.states()[static_cast<std::size_t>(k)].time;
  const ins::ImuPreintegration pre = ins::preintegrate(imu.samplesOver(s.time, tk), s.time, tk, bias, imu.noise);
  // Gravity at mid-interval, as the IMU factor takes it (from the prediction, not the solved k).
  const ins::PredictedState x = pre.predict(p, v, q, normalGravityEcef(p + 0.5 * (tk - s.time) * v), bias);
  AntennaPrediction out;
  out.atJ = problem.antennaPosition(j);
  out.atK = x.p + x.q * imu.leverArm;
  // p_pred = ... + C_j dP; a = p + R l with R = R_pred exp(dphi): da = -R_pred [l]x dphi.
  Eigen::Matrix<double, 3, 9> J = Eigen::Matrix<double, 3, 9>::Zero();
  J.block<3, 3>(0, 6) = q.toRotationMatrix();
  out.positionCovariance = J * pre.covariance() * J.transpose();
  J.block<3, 3>(0, 0) = -x.q.toRotationMatrix() * skew(imu.leverArm);
  out.fullCovariance = J * pre.covariance() * J.transpose();
  return out;
}

// One satellite's time-differenced SD carrier against the predicted SD range change.
struct SdInnovation {
  gnss::SatId sat;
  int arc = -1;
  bool arcBreaks = false;
  double wavelength = 0;        // m
  double nu = 0, variance = 0;  // m, m^2 (the SD carrier variance of one epoch)
  Eigen::Vector3d lineOfSight = Eigen::Vector3d::Zero();
};

double sdRange(const SatelliteGeometry& g, const Eigen::Vector3d& antenna) {
  return factors::sagnacRange(g.roverSat, antenna.data()) - g.baseRange + (g.roverTroposphere - g.baseTroposphere);
}

std::map<Key, const CarrierSingleDifference*> carriersOf(const SessionEpoch& e) {
  std::map<Key, const CarrierSingleDifference*> out;
  for (const auto& c : e.carriers) out[{c.sat, c.code}] = &c;
  return out;
}

// The SD variances of a set's satellites (reference first) from its DD covariance
// C = diag(s_i) + s_ref 1 1^T (gnss/double_difference.h). With one DD only s_i + s_ref is known;
// it is split in halves, which gives that DD's variance exactly.
std::vector<double> sdVariances(const gnss::DoubleDifferenceSet& set) {
  const Eigen::MatrixXd& C = set.covarianceMetres;
  const double ref = set.size() >= 2 ? C(0, 1) : 0.5 * C(0, 0);
  std::vector<double> out{ref};
  for (Eigen::Index i = 0; i < C.rows(); ++i) out.push_back(C(i, i) - ref);
  return out;
}

// The epochs j and k of one pair, with their carriers and arcs by satellite and signal.
struct EpochPair {
  int j = -1, k = -1;
  const SessionEpoch *ej = nullptr, *ek = nullptr;
  std::map<Key, const CarrierSingleDifference*> carriersJ, carriersK;
  const std::map<Key, int>*arcsJ = nullptr, *arcsK = nullptr;
};

void addSetInnovations(const EpochPair& pair, const gnss::DoubleDifferenceSet& set, const AntennaPrediction& antenna,
                       std::vector<ImuInnovation>& out) {
  const SessionEpoch &ej = *pair.ej, &ek = *pair.ek;
  const auto &carriersJ = pair.carriersJ, &carriersK = pair.carriersK;
  const auto &arcsJ = *pair.arcsJ, &arcsK = *pair.arcsK;
  const int j = pair.j, k = pair.k;
  const std::vector<double> variances = sdVariances(set);
  std::vector<SdInnovation> members;  // members[0] is the reference where it has an innovation
  for (std::size_t m = 0; m <= set.size(); ++m) {
    const gnss::SatId sat = m == 0 ? set.reference : set.sats[m - 1];
    const Key key{sat, set.code};
    const auto ck = carriersK.find(key), cj = carriersJ.find(key);
    const auto gk = ek.geometry.find(sat), gj = ej.geometry.find(sat);
    const auto ak = arcsK.find(key);
    if (ck == carriersK.end() || cj == carriersJ.end() || gk == ek.geometry.end() || gj == ej.geometry.end() ||
        ak == arcsK.end() || cj->second->baseCode != ck->second->baseCode)
      continue;
    const auto aj = arcsJ.find(key);
    SdInnovation s;
    s.sat = sat;
    s.arc = ak->second;
    s.arcBreaks = aj == arcsJ.end() || aj->second != ak->second;
    s.wavelength = set.wavelengthOf(sat);
    s.nu = s.wavelength * (ck->second->phaseCycles - cj->second->phaseCycles) -
           (sdRange(gk->second, antenna.atK) - sdRange(gj->second, antenna.atJ));
    s.variance = variances[m];
    s.lineOfSight = (gk->second.roverSat - antenna.atK).normalized();
    members.push_back(s);
  }
  if (members.size() < 2) return;
  // The pivot: the reference, else the member of smallest variance (the highest).
  std::size_t pivot = 0;
  if (members[0].sat != set.reference)
    for (std::size_t m = 1; m < members.size(); ++m)
      if (members[m].variance < members[pivot].variance) pivot = m;
  const SdInnovation& p = members[pivot];
  for (std::size_t m = 0; m < members.size(); ++m) {
    if (m == pivot) continue;
    const SdInnovation& s = members[m];
    const Eigen::Vector3d g = s.lineOfSight - p.lineOfSight;
    ImuInnovation d;
    d.epoch = k;
    d.previousEpoch = j;
    d.sat = s.sat;
    d.pivot = p.sat;
    d.code = set.code;
    d.wavelength = s.wavelength;
    d.pivotWavelength = p.wavelength;
    d.arc = s.arc;
    d.pivotArc = p.arc;
    d.arcBreaks = s.arcBreaks;
    d.pivotArcBreaks = p.arcBreaks;
    d.innovation = s.nu - p.nu;
    d.carrierVariance = 2.0 * (s.variance + p.variance);
    d.positionVariance = g.dot(antenna.positionCovariance * g);
    d.attitudeVariance = g.dot(antenna.fullCovariance * g) - d.positionVariance;
    out.push_back(d);
  }
}

SlipCandidate candidate(int arc, int epoch, double statistic, double threshold, double jumpCycles) {
  SlipCandidate c;
  c.arc = arc;
  c.epoch = epoch;
  c.detector = "imu_innovation";
  c.statistic = statistic;
  c.threshold = threshold;
  c.jumpCycles = jumpCycles;
  return c;
}

// The test and the attribution of one DD group (one pivot, epoch and signal).
void screenGroup(const std::vector<ImuInnovation>& group, double z, std::vector<SlipCandidate>& out) {
  std::vector<double> d, sigma;
  int flagged = 0;
  for (const auto& g : group) {
    d.push_back(g.innovation);
    sigma.push_back(std::sqrt(g.variance()));
    flagged += std::abs(d.back()) > z * sigma.back();
  }
  if (flagged == 0) return;
  // A pivot whose own arc breaks here (LLI, a pre-screen, a gap) is the first suspect, whatever
  // the number of DDs: with one DD its slip would otherwise go to the other satellite.
  if (group.size() >= 2 || group.front().pivotArcBreaks) {
    // A pivot slip of J cycles moves every d_i by -lambda J.
    const double shift = median(d);
    int cleared = 0;
    for (std::size_t i = 0; i < d.size(); ++i)
      cleared += std::abs(d[i]) > z * sigma[i] && std::abs(d[i] - shift) <= z * sigma[i];
    if (cleared >= 2 || (cleared >= 1 && group.front().pivotArcBreaks)) {
      const ImuInnovation& g = group.front();
      out.push_back(candidate(g.pivotArc, g.epoch, std::abs(shift) / median(sigma), z, -shift / g.pivotWavelength));
      for (auto& x : d) x -= shift;
    }
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    if (std::abs(d[i]) > z * sigma[i])
      out.push_back(candidate(group[i].arc, group[i].epoch, std::abs(d[i]) / sigma[i], z, d[i] / group[i].wavelength));
}

}  // namespace

double ImuInnovation::normalized() const { return innovation / std::sqrt(variance()); }

std::vector<ImuInnovation> imuInnovations(const SessionProblem& problem, const ImuInnovationOptions& options) {
  std::vector<ImuInnovation> out;
  if (!problem.hasImu()) return out;
  const auto arcs = arcsByEpoch(problem);
  const auto& epochs = problem.session().epochs;
  std::optional<int> previous;  // the last GNSS (not IMU-only) epoch
  for (int k = 0; k < static_cast<int>(epochs.size()); ++k) {
    if (epochs[static_cast<std::size_t>(k)].imuOnly) continue;
    const std::optional<int> j = previous;
    previous = k;
    if (!j || epochs[static_cast<std::size_t>(k)].time - epochs[static_cast<std::size_t>(*j)].time > options.maxInterval)
      continue;
    EpochPair pair;
    pair.j = *j;
    pair.k = k;
    pair.ej = &epochs[static_cast<std::size_t>(*j)];
    pair.ek = &epochs[static_cast<std::size_t>(k)];
    pair.carriersJ = carriersOf(*pair.ej);
    pair.carriersK = carriersOf(*pair.ek);
    pair.arcsJ = &arcs[static_cast<std::size_t>(*j)];
    pair.arcsK = &arcs[static_cast<std::size_t>(k)];
    const AntennaPrediction antenna = predictAntenna(problem, *j, k);
    for (const auto& set : pair.ek->sets)
      if (set.observable == gnss::DdObservable::Carrier) addSetInnovations(pair, set, antenna, out);
  }
  return out;
}

std::vector<SlipCandidate> screenImuInnovations(const SessionProblem& problem, const ImuInnovationOptions& options) {
  const double z = twoSidedNormalQuantile(options.falseAlarm);
  const std::vector<ImuInnovation> all = imuInnovations(problem, options);
  std::vector<SlipCandidate> out;
  for (std::size_t begin = 0; begin < all.size();) {
    std::size_t end = begin + 1;
    while (end < all.size() && all[end].epoch == all[begin].epoch && all[end].pivot == all[begin].pivot &&
           all[end].code == all[begin].code)
      ++end;
    screenGroup(std::vector<ImuInnovation>(all.begin() + static_cast<std::ptrdiff_t>(begin),
                                           all.begin() + static_cast<std::ptrdiff_t>(end)),
                z, out);
    begin = end;
  }
  return out;
}

}  // namespace slipguard::graph
