#include "slipguard/graph/atmosphere_model.h"

#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"

#include <algorithm>
#include <cmath>

namespace slipguard::graph {

IonosphereMode ionosphereMode(const std::string& text) {
  if (text == "auto") return IonosphereMode::Auto;
  if (text == "off") return IonosphereMode::Off;
  if (text == "weighted") return IonosphereMode::Weighted;
  if (text == "float") return IonosphereMode::Float;
  throw Error("ionosphere: expected auto, off, weighted or float, got '" + text + "'");
}

TroposphereMode troposphereMode(const std::string& text) {
  if (text == "auto") return TroposphereMode::Auto;
  if (text == "model") return TroposphereMode::Model;
  if (text == "estimate") return TroposphereMode::Estimate;
  throw Error("troposphere: expected auto, model or estimate, got '" + text + "'");
}

AtmosphereModel chooseAtmosphere(IonosphereMode ionosphere, TroposphereMode troposphere, double baselineKm,
                                 double heightDifferenceM) {
  AtmosphereModel m;
  m.baselineKm = baselineKm;
  m.heightDifferenceM = heightDifferenceM;
  if (ionosphere == IonosphereMode::Auto)
    ionosphere = baselineKm < kIonosphereAutoKm ? IonosphereMode::Off : IonosphereMode::Weighted;
  if (ionosphere != IonosphereMode::Off) {
    m.ionosphere = true;
    m.ionosphereUsed = ionosphere == IonosphereMode::Weighted ? "weighted" : "float";
    m.ionosphereSigma = ionosphere == IonosphereMode::Weighted ? std::max(kIonosphereSigmaMin, kIonosphereSigmaPerKm * baselineKm)
                                                              : kIonosphereFloatSigma;
    m.ionosphereWalk = std::max(kIonosphereWalkMin, kIonosphereWalkPerKm * baselineKm);
  }
  if (troposphere == TroposphereMode::Auto)
    troposphere = baselineKm > kTroposphereAutoKm || std::abs(heightDifferenceM) > kTroposphereAutoHeightM
                      ? TroposphereMode::Estimate
                      : TroposphereMode::Model;
  if (troposphere == TroposphereMode::Estimate) {
    m.wetZenith = true;
    m.troposphereUsed = "estimate";
    m.wetZenithSigma = kWetZenithSigma;
    m.wetZenithWalk = kWetZenithWalk;
  }
  return m;
}

AtmosphereModel chooseAtmosphere(IonosphereMode ionosphere, TroposphereMode troposphere, const Session& session) {
  const auto first = std::find_if(session.epochs.begin(), session.epochs.end(), [](const SessionEpoch& e) { return e.sppValid; });
  if (first == session.epochs.end()) return chooseAtmosphere(ionosphere, troposphere, 0.0, 0.0);
  const Eigen::Vector3d rover = first->sppPosition;
  const double km = (rover - session.basePosition).norm() * 1e-3;
  const double dh = ecefToGeodetic(rover).h - ecefToGeodetic(session.basePosition).h;
  return chooseAtmosphere(ionosphere, troposphere, km, dh);
}

}  // namespace slipguard::graph
