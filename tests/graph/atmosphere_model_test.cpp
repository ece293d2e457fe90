// The atmosphere choice (graph/atmosphere_model.h): auto by baseline length and height
// difference at the documented thresholds, the explicit modes whatever the length, the sigmas
// growing with the baseline, and the words of the config.
#include "slipguard/graph/atmosphere_model.h"

#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

TEST(AtmosphereModel, AutoChoosesByBaselineAndHeight) {
  const AtmosphereModel shortBaseline = chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 5.3, 20.0);
  EXPECT_FALSE(shortBaseline.ionosphere);
  EXPECT_FALSE(shortBaseline.wetZenith);
  EXPECT_EQ(shortBaseline.ionosphereUsed, "off");
  EXPECT_EQ(shortBaseline.troposphereUsed, "model");
  const AtmosphereModel middle = chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 7.0, 20.0);
  EXPECT_TRUE(middle.ionosphere);
  EXPECT_EQ(middle.ionosphereUsed, "weighted");
  EXPECT_FALSE(middle.wetZenith);
  EXPECT_TRUE(chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 7.0, 250.0).wetZenith);  // heights apart
  EXPECT_TRUE(chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 7.0, -250.0).wetZenith);
  EXPECT_TRUE(chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 8.5, 20.0).wetZenith);
  const AtmosphereModel longBaseline = chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, 40.0, 0.0);
  EXPECT_TRUE(longBaseline.ionosphere);
  EXPECT_TRUE(longBaseline.wetZenith);
  EXPECT_EQ(longBaseline.troposphereUsed, "estimate");
  EXPECT_DOUBLE_EQ(longBaseline.wetZenithSigma, kWetZenithSigma);
  EXPECT_DOUBLE_EQ(longBaseline.wetZenithWalk, kWetZenithWalk);
}

TEST(AtmosphereModel, SigmasGrowWithTheBaseline) {
  const AtmosphereModel ten = chooseAtmosphere(IonosphereMode::Weighted, TroposphereMode::Model, 10.0, 0.0);
  const AtmosphereModel forty = chooseAtmosphere(IonosphereMode::Weighted, TroposphereMode::Model, 40.0, 0.0);
  EXPECT_NEAR(ten.ionosphereSigma, 0.03, 1e-12);
  EXPECT_NEAR(forty.ionosphereSigma, 0.12, 1e-12);
  EXPECT_NEAR(forty.ionosphereWalk, 0.002, 1e-12);
  // Short: the floors.
  const AtmosphereModel metre = chooseAtmosphere(IonosphereMode::Weighted, TroposphereMode::Model, 0.001, 0.0);
  EXPECT_DOUBLE_EQ(metre.ionosphereSigma, kIonosphereSigmaMin);
  EXPECT_DOUBLE_EQ(metre.ionosphereWalk, kIonosphereWalkMin);
  // Float: loose whatever the length; off and model: nothing estimated even at 40 km.
  EXPECT_DOUBLE_EQ(chooseAtmosphere(IonosphereMode::Float, TroposphereMode::Model, 1.0, 0.0).ionosphereSigma, kIonosphereFloatSigma);
  const AtmosphereModel none = chooseAtmosphere(IonosphereMode::Off, TroposphereMode::Model, 40.0, 500.0);
  EXPECT_FALSE(none.ionosphere);
  EXPECT_FALSE(none.wetZenith);
  EXPECT_TRUE(chooseAtmosphere(IonosphereMode::Off, TroposphereMode::Estimate, 0.5, 0.0).wetZenith);
}

// A session: the first epoch with a valid single-point position decides (an epoch without one
// holds a zero vector, which is 6,400 km from any base).
TEST(AtmosphereModel, SessionBaselineFromTheFirstValidSinglePointPosition) {
  Session session;
  session.basePosition = geodeticToEcef({0.6135, 2.3905, 60.0});
  SessionEpoch none, valid;
  valid.sppValid = true;
  const Eigen::Matrix3d enuToEcef = rotationEcefToEnu(0.6135, 2.3905).transpose();
  valid.sppPosition = session.basePosition + enuToEcef * Eigen::Vector3d(12000.0, 16000.0, 300.0);
  session.epochs = {none, valid};
  const AtmosphereModel m = chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, session);
  EXPECT_NEAR(m.baselineKm, 20.0, 0.01);
  EXPECT_NEAR(m.heightDifferenceM, 300.0 + 31.4, 1.0);  // the plane 20 km out is 31 m above the ellipsoid
  EXPECT_TRUE(m.ionosphere);
  session.epochs = {none};
  EXPECT_EQ(chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, session).baselineKm, 0.0);
  EXPECT_FALSE(chooseAtmosphere(IonosphereMode::Auto, TroposphereMode::Auto, session).ionosphere);
}

TEST(AtmosphereModel, ConfigWords) {
  EXPECT_EQ(ionosphereMode("auto"), IonosphereMode::Auto);
  EXPECT_EQ(ionosphereMode("off"), IonosphereMode::Off);
  EXPECT_EQ(ionosphereMode("weighted"), IonosphereMode::Weighted);
  EXPECT_EQ(ionosphereMode("float"), IonosphereMode::Float);
  EXPECT_EQ(troposphereMode("auto"), TroposphereMode::Auto);
  EXPECT_EQ(troposphereMode("model"), TroposphereMode::Model);
  EXPECT_EQ(troposphereMode("estimate"), TroposphereMode::Estimate);
  EXPECT_THROW(ionosphereMode("iono-free"), Error);
  EXPECT_THROW(troposphereMode(""), Error);
}

}  // namespace
}  // namespace slipguard::graph
