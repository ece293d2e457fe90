#pragma once
// Which atmosphere the batch estimates, from the config's `ionosphere` and `troposphere` and the
// baseline length (issue 24).
//
// Ionosphere (per satellite a single-differenced slant delay, m at f_L1, a random walk in time,
// graph/atmosphere_states.h):
//   off       not estimated: the DDs are taken to have none (short baselines).
//   weighted  a prior N(0, sigma_I) on each satellite's first state, sigma_I growing with the
//             baseline: kIonosphereSigmaPerKm x L (about twice the DD ionosphere of
//             1.5 mm/km at zenith the issue measures, for the obliquity of low satellites),
//             at least kIonosphereSigmaMin.
//   float     the prior loose (kIonosphereFloatSigma): the code and the walk alone separate
//             ionosphere and ambiguity.
//   auto      off below kIonosphereAutoKm, weighted beyond. Below it the DD ionosphere is under
//             ~1 cm at zenith (a tenth of a narrow lane), where the short-baseline model fixes
//             today (sept_3034, cssrlib_078 at 5.3 km): estimating it would only cost time.
// The walk's density is kIonosphereWalkPerKm x L (at least kIonosphereWalkMin): the DD
// ionosphere changes with elevation and with the rover's distance, a few per cent a minute.
// Troposphere (one relative zenith wet delay, rover - base, random walk, Niell wet mapping):
//   model     Saastamoinen at each end only (what the solve did before).
//   estimate  a prior N(0, kWetZenithSigma) on the first state, walk kWetZenithWalk.
//   auto      estimate beyond kTroposphereAutoKm or where the heights differ by more than
//             kTroposphereAutoHeightM (the wet delays of two sites then differ by more than
//             about a centimetre at zenith); model otherwise.
#include "slipguard/graph/session_observations.h"

#include <string>

namespace slipguard::graph {

enum class IonosphereMode { Auto, Off, Weighted, Float };
enum class TroposphereMode { Auto, Model, Estimate };

/// Parses "auto" | "off" | "weighted" | "float" (throws slipguard::Error naming the key otherwise).
IonosphereMode ionosphereMode(const std::string& text);
/// Parses "auto" | "model" | "estimate".
TroposphereMode troposphereMode(const std::string& text);

constexpr double kIonosphereAutoKm = 6.0;
constexpr double kIonosphereSigmaPerKm = 3e-3;   // m per km of baseline
constexpr double kIonosphereSigmaMin = 0.005;    // m
constexpr double kIonosphereFloatSigma = 10.0;   // m
constexpr double kIonosphereWalkPerKm = 5e-5;    // m/sqrt(s) per km
constexpr double kIonosphereWalkMin = 2e-4;      // m/sqrt(s)
constexpr double kTroposphereAutoKm = 8.0;
constexpr double kTroposphereAutoHeightM = 200.0;
constexpr double kWetZenithSigma = 0.1;          // m
constexpr double kWetZenithWalk = 1e-4;          // m/sqrt(s) (6 mm per sqrt(h))

/// What the problem estimates, with the sigmas (0 where off), and what to report.
struct AtmosphereModel {
  bool ionosphere = false;
  double ionosphereSigma = 0.0, ionosphereWalk = 0.0;  // m, m/sqrt(s)
  bool wetZenith = false;
  double wetZenithSigma = 0.0, wetZenithWalk = 0.0;    // m, m/sqrt(s)
  std::string ionosphereUsed = "off", troposphereUsed = "model";
  double baselineKm = 0.0, heightDifferenceM = 0.0;
};

/// The choice for a baseline of `baselineKm` and rover - base height `heightDifferenceM`.
AtmosphereModel chooseAtmosphere(IonosphereMode ionosphere, TroposphereMode troposphere, double baselineKm,
                                 double heightDifferenceM);
/// The same for a session: the baseline and height difference at its first epoch with a single-
/// point position (none: taken as a zero baseline).
AtmosphereModel chooseAtmosphere(IonosphereMode ionosphere, TroposphereMode troposphere, const Session& session);

}  // namespace slipguard::graph
