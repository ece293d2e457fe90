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
