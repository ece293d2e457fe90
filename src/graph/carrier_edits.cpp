#include "slipguard/graph/carrier_edits.h"

namespace slipguard::graph {

void shiftCarrier(Session& session, const gnss::SatId& sat, const std::string& code, int first, int last, double cycles) {
  for (int k = std::max(first, 0); k <= last && k < static_cast<int>(session.epochs.size()); ++k) {
    SessionEpoch& epoch = session.epochs[static_cast<std::size_t>(k)];
    for (auto& c : epoch.carriers)
      if (c.sat == sat && c.code == code) c.phaseCycles += cycles;
    for (auto& set : epoch.sets) {
      if (set.observable != gnss::DdObservable::Carrier || set.code != code || set.system != sat.system) continue;
      // DD_i = SD_i - SD_ref: the satellite's own DD moves with it, the reference's move against it.
      if (set.reference == sat) {
        set.values.array() -= cycles;
        set.metres.array() -= cycles * set.wavelength;
      } else if (const int i = set.indexOf(sat); i >= 0) {
        set.values(i) += cycles;
        set.metres(i) += cycles * set.wavelength;
      }
    }
  }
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
