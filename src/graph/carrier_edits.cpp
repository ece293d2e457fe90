#include "slipguard/graph/carrier_edits.h"

#include <algorithm>

namespace slipguard::graph {

void shiftCarrier(Session& session, const gnss::SatId& sat, const std::string& code, int first, int last, double cycles) {
  for (int k = std::max(first, 0); k <= last && k < static_cast<int>(session.epochs.size()); ++k) {
    SessionEpoch& epoch = session.epochs[static_cast<std::size_t>(k)];
    for (auto& c : epoch.carriers)
      if (c.sat == sat && c.code == code) c.phaseCycles += cycles;
    for (auto& set : epoch.sets) {
      if (set.observable != gnss::DdObservable::Carrier || set.code != code || set.system != sat.system) continue;
      // DD_i = SD_i - SD_ref: the satellite's own DD moves with it, the reference's move against it.
      // (An FDMA set's values are metres, each cycle of the satellite's own wavelength; the slip
      // stage never repairs GLONASS, but an edit stays consistent.)
      const double metres = cycles * set.wavelengthOf(sat);
      const double inValues = set.fdma ? metres : cycles;
      if (set.reference == sat) {
        set.values.array() -= inValues;
        set.metres.array() -= metres;
      } else if (const int i = set.indexOf(sat); i >= 0) {
        set.values(i) += inValues;
        set.metres(i) += metres;
      }
    }
  }
}

namespace {
Eigen::VectorXd without(const Eigen::VectorXd& v, Eigen::Index i) {
  Eigen::VectorXd out(v.size() - 1);
  out << v.head(i), v.tail(v.size() - i - 1);
  return out;
}
Eigen::MatrixXd without(const Eigen::MatrixXd& m, Eigen::Index i) {
  const Eigen::Index n = m.rows(), t = n - i - 1;
  Eigen::MatrixXd out(n - 1, n - 1);
  out << m.topLeftCorner(i, i), m.topRightCorner(i, t), m.bottomLeftCorner(t, i), m.bottomRightCorner(t, t);
  return out;
}
bool isCarrierSetOf(const gnss::DoubleDifferenceSet& set, const gnss::SatId& sat, const std::string& code) {
  return set.observable == gnss::DdObservable::Carrier && set.code == code && set.system == sat.system;
}
}  // namespace

bool dropCarrier(Session& session, const gnss::SatId& sat, const std::string& code, int first, int last) {
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(session.epochs.size()) - 1);
  for (int k = first; k <= last; ++k)
    for (const auto& set : session.epochs[static_cast<std::size_t>(k)].sets)
      if (isCarrierSetOf(set, sat, code) && set.reference == sat) return false;
  for (int k = first; k <= last; ++k) {
    SessionEpoch& epoch = session.epochs[static_cast<std::size_t>(k)];
    auto& c = epoch.carriers;
    c.erase(std::remove_if(c.begin(), c.end(), [&](const CarrierSingleDifference& d) { return d.sat == sat && d.code == code; }),
            c.end());
    for (auto& set : epoch.sets) {
      if (!isCarrierSetOf(set, sat, code)) continue;
      const int i = set.indexOf(sat);
      if (i < 0) continue;
      const auto at = static_cast<std::ptrdiff_t>(i);
      set.sats.erase(set.sats.begin() + at);
      set.wavelengths.erase(set.wavelengths.begin() + at);
      if (static_cast<std::size_t>(i) < set.slipFlag.size()) set.slipFlag.erase(set.slipFlag.begin() + at);
      set.values = without(set.values, i);
      set.metres = without(set.metres, i);
      set.covariance = without(set.covariance, i);
      set.covarianceMetres = without(set.covarianceMetres, i);
    }
    auto& sets = epoch.sets;
    sets.erase(std::remove_if(sets.begin(), sets.end(), [](const gnss::DoubleDifferenceSet& s) { return s.sats.empty(); }),
               sets.end());
  }
  return true;
}

bool setArcLink(Session& session, const gnss::SatId& sat, const std::string& code, int epoch, ArcLink link) {
  if (epoch < 0 || epoch >= static_cast<int>(session.epochs.size())) return false;
  for (auto& c : session.epochs[static_cast<std::size_t>(epoch)].carriers)
    if (c.sat == sat && c.code == code) {
      c.link = link;
      return true;
    }
  return false;
}

}  // namespace slipguard::graph
