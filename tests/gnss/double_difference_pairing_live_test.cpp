// EpochPairReader with a live base (ObservationSource::Fetch::NotYet): the base epoch of a rover
// epoch's time is waited for at most baseWait, then the newest base epoch is held with its age
// up to maxBaseAge; older than that, the rover epoch is passed over; never a stall.
#include "slipguard/gnss/double_difference_pairing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <deque>

namespace slipguard::gnss {
namespace {

// A source whose epochs come out one by one; after them it says NotYet (a live stream that went
// quiet) or End.
class ScriptedSource : public ObservationSource {
 public:
  ScriptedSource(std::deque<ObservationEpoch> epochs, bool live) : epochs_(std::move(epochs)), live_(live) {}
  const ObservationHeader& header() const override { return header_; }
  const std::string& name() const override { return name_; }
  Fetch fetch(ObservationEpoch& epoch, double) override {
    ++fetches;
    if (epochs_.empty()) return live_ ? Fetch::NotYet : Fetch::End;
    epoch = epochs_.front();
    epochs_.pop_front();
    return Fetch::Epoch;
  }
  int fetches = 0;

 private:
  std::deque<ObservationEpoch> epochs_;
  bool live_;
  ObservationHeader header_;
  std::string name_ = "scripted";
};

std::deque<ObservationEpoch> epochsAt(const GpsTime& t0, int n) {
  std::deque<ObservationEpoch> out;
  for (int i = 0; i < n; ++i) {
    ObservationEpoch e;
    e.time = t0 + i;
    out.push_back(e);
  }
  return out;
}

TEST(EpochPairReaderLive, LateBaseHeldWithItsAgeThenPassedOver) {
  const GpsTime t0 = GpsTime::fromWeekSow(2320, 100.0);
  ScriptedSource rover(epochsAt(t0, 6), false), base(epochsAt(t0, 2), true);
  EpochPairReader pairs(rover, base);
  std::vector<std::pair<double, double>> held;  // (before, t) the interpolator was asked for
  pairs.interpolateBase(
      [&](const ObservationEpoch& before, const ObservationEpoch& after, const GpsTime& t) {
        EXPECT_EQ(before.time, after.time);  // a hold: never a base epoch after the rover's
        held.emplace_back(before.time - t0, t - t0);
        ObservationEpoch e = before;
        e.time = t;
        return e;
      },
      60.0);
  pairs.liveBase(0.05, 2.5);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::pair<double, double>> got;  // rover time, base age
  ObservationEpoch r, b;
  while (pairs.next(r, b)) got.emplace_back(r.time - t0, pairs.lastBaseAge());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<std::pair<double, double>> expected{{0, 0}, {1, 0}, {2, 1}, {3, 2}};
  EXPECT_EQ(got, expected);
  EXPECT_EQ(held, (std::vector<std::pair<double, double>>{{1, 2}, {1, 3}}));
  EXPECT_EQ(pairs.lateBasePairs(), 2u);
  EXPECT_EQ(pairs.unmatchedRoverEpochs(), 2u);  // t4, t5: the base epoch 3 and 4 s old
  EXPECT_LT(seconds, 1.0);  // 4 waits of at most 0.05 s (a fake source returns at once)
}

TEST(EpochPairReaderLive, FileSourcesPairAsBefore) {
  const GpsTime t0 = GpsTime::fromWeekSow(2320, 100.0);
  ScriptedSource rover(epochsAt(t0, 4), false), base(epochsAt(t0 + 1, 2), false);
  EpochPairReader pairs(rover, base);
  ObservationEpoch r, b;
  std::vector<double> got;
  while (pairs.next(r, b)) got.push_back(r.time - t0);
  EXPECT_EQ(got, (std::vector<double>{1, 2}));
  EXPECT_TRUE(pairs.baseEnded());
}

}  // namespace
}  // namespace slipguard::gnss
