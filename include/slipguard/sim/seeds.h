#pragma once
// Independent random streams from one scenario seed, so adding an IMU or a satellite does not
// change the noise of the others: stream = splitmix64(seed, purpose, index).
#include <cstdint>

namespace slipguard::sim {

/// SplitMix64 finaliser of (seed, purpose, index) (Steele, Lea, Flood 2014).
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index = 0);

enum SeedPurpose : std::uint64_t {
  kSeedVibration = 1,
  kSeedImu = 2,
  kSeedTiming = 3,
  kSeedGnssNoise = 4,
  kSeedSlips = 5,
  kSeedClock = 6,
  kSeedAmbiguity = 7,
  kSeedMultipathBursts = 8,
  kSeedTroposphere = 9,
};

}  // namespace slipguard::sim
