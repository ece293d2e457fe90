// Slip injection on hand-made epochs: the list format, every bad request, the exact change of
// the phase from the slip's epoch on (and of nothing else), and the random draws.
#include "gnss/observation_compare.h"
#include "slipguard/core/error.h"
#include "slipguard/gnss/slip_injection.h"
#include "test_support.h"

#include <map>
#include <set>
#include <tuple>

using namespace slipguard;
using gnss::SatId;

namespace {

const GpsTime kStart(1403252700, 0.0);

gnss::ObservationValue value(double v, int lli = 0, int ssi = 7) {
  gnss::ObservationValue o;
  o.value = v;
  o.lli = static_cast<std::uint8_t>(lli);
  o.ssi = static_cast<std::uint8_t>(ssi);
  return o;
}

// 20 epochs at 1 s: G01 (C1C L1C L2W) throughout, its L1C flagged (LLI 1) at epoch 4; G02 (L1C
// L2W) away at epochs 5-7; E11 (L1C L5Q) without L5Q at epoch 3.
std::vector<gnss::ObservationEpoch> epochs() {
  std::vector<gnss::ObservationEpoch> out;
  for (int i = 0; i < 20; ++i) {
    gnss::ObservationEpoch e;
    e.time = kStart + i;
    gnss::SatelliteObservation g1{SatId::parse("G01"), {}};
    g1.values["C1C"] = value(21000000.123 + i);
    g1.values["L1C"] = value(110000000.456 + 10 * i, i == 4 ? 1 : 0);
    g1.values["L2W"] = value(85700000.789 + 8 * i, 0, 5);
    e.satellites.push_back(g1);
    if (i < 5 || i > 7) {
      gnss::SatelliteObservation g2{SatId::parse("G02"), {}};
      g2.values["L1C"] = value(120000000.5 - 3 * i);
      g2.values["L2W"] = value(93500000.25 - 2 * i);
      e.satellites.push_back(g2);
    }
    gnss::SatelliteObservation e11{SatId::parse("E11"), {}};
    e11.values["L1C"] = value(130000000.0 + i);
    if (i != 3) e11.values["L5Q"] = value(97000000.0 + i);
    e.satellites.push_back(e11);
    out.push_back(e);
  }
  return out;
}

// The cycles the slips add to `code` of `sat` at epoch `index`: every slip at or before it.
test::ExpectedShift shiftOf(const std::vector<gnss::InjectedSlip>& slips) {
  return [slips](std::size_t index, const SatId& sat, const std::string& code) {
    double sum = 0.0;
    for (const auto& s : slips)
      if (s.sat == sat && s.signal == code && s.epochIndex <= index) sum += static_cast<double>(s.cycles);
    return sum;
  };
}

// The message of the slipguard::Error that `f` throws ("" if none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.message();
  }
  return "";
}

}  // namespace

TEST(SlipInjection, ParsesTimesIndicesAndSigns) {
  const auto r = gnss::parseSlipList("1403252718:G05:L1C:3,@12:E11:L5Q:-2,1403252718.5:C23:L2I:+7");
  ASSERT_EQ(r.size(), 3u);
  EXPECT_FALSE(r[0].epochIndex);
  EXPECT_EQ(r[0].time, GpsTime(1403252718, 0.0));
  EXPECT_EQ(r[0].sat.toString(), "G05");
  EXPECT_EQ(r[0].signal, "L1C");
  EXPECT_EQ(r[0].cycles, 3);
  EXPECT_EQ(*r[1].epochIndex, 12u);
  EXPECT_EQ(r[1].sat.toString(), "E11");
  EXPECT_EQ(r[1].cycles, -2);
  EXPECT_EQ(r[2].time, GpsTime(1403252718, 0.5));
  EXPECT_EQ(r[2].cycles, 7);
}

TEST(SlipInjection, MalformedListsNameTheItem) {
  const std::map<std::string, std::string> bad = {
      {"G05:L1C:3", "four fields"},
      {"1403252718:G05:L1C:3:", "four fields"},
      {"noon:G05:L1C:3", "bad GPST seconds"},
      {"@-1:G05:L1C:3", "bad epoch index"},
      {"@x:G05:L1C:3", "bad epoch index"},
      {"1:X05:L1C:3", "bad satellite"},
      {"1:G05:C1C:3", "not a RINEX 3 carrier-phase code"},
      {"1:G05:L1:3", "not a RINEX 3 carrier-phase code"},
      {"1:G05:L1C:0", "non-zero integer"},
      {"1:G05:L1C:1.5", "non-zero integer"},
      {"1:G05:L1C:3,,1:G07:L1C:3", "empty item"},
      {"1:G05:L1C:3,", "comma at the end"},
      {"", "no slip given"},
  };
  for (const auto& [list, why] : bad) {
    const std::string message = errorOf([&] { gnss::parseSlipList(list); });
    EXPECT_NE(message.find(why), std::string::npos) << "list '" << list << "': " << message;
  }
  EXPECT_NE(errorOf([] { gnss::parseSlipList("1:G05:L1C:3,1:G07:L1C:x"); }).find("'1:G07:L1C:x'"), std::string::npos);
}

TEST(SlipInjection, RequestsTheFileCannotTakeAreRefused) {
  const auto e = epochs();
  const std::map<std::string, std::string> bad = {
      {"@20:G01:L1C:1", "has 20 epochs"},
      {"1403252699:G01:L1C:1", "no epoch at GPST 1403252699.000"},
      {"1403252700.5:G01:L1C:1", "no epoch at GPST"},
      {"@0:G09:L1C:1", "satellite G09 is not in the file"},
      {"@0:G01:L5Q:1", "signal L5Q of G01 is not in the file (its carriers: L1C, L2W)"},
      {"@6:G02:L1C:1", "G02 is not observed at epoch @6 (GPST 1403252706.000)"},
      {"@3:E11:L5Q:1", "E11 has no L5Q carrier value at epoch @3"},
      {"@2:G01:L1C:1,1403252702:G01:L1C:-4", "a second slip of G01 L1C at epoch @2"},
  };
  for (const auto& [list, why] : bad) {
    const std::string message = errorOf([&] { gnss::placeSlipRequests(gnss::parseSlipList(list), e); });
    EXPECT_NE(message.find(why), std::string::npos) << "list '" << list << "': " << message;
  }
}

TEST(SlipInjection, PhaseMovesByExactlyTheCyclesFromItsEpochOnAndNothingElseChanges) {
  const auto original = epochs();
  auto slipped = original;
  // Two slips of one carrier add up; G02's slip goes on after its outage; 1403252704 is @4,
  // where G01 L1C carries an LLI that must stay.
  const auto slips = gnss::placeSlipRequests(
      gnss::parseSlipList("1403252704:G01:L1C:3,@9:G01:L1C:-1,@2:G02:L2W:-7,@15:E11:L5Q:10"), original);
  ASSERT_EQ(slips.size(), 4u);
  EXPECT_EQ(slips[0].epochIndex, 4u);
  EXPECT_EQ(slips[0].time, kStart + 4);
  gnss::applySlips(slips, slipped);
  EXPECT_EQ(test::observationDifferences(original, slipped, shiftOf(slips)), "");
  // The check itself sees a change: without the expected shift it reports one.
  EXPECT_NE(test::observationDifferences(original, slipped), "");
  EXPECT_DOUBLE_EQ(slipped[3].satellites[0].values.at("L1C").value, original[3].satellites[0].values.at("L1C").value);
  EXPECT_DOUBLE_EQ(slipped[4].satellites[0].values.at("L1C").value - original[4].satellites[0].values.at("L1C").value, 3.0);
  EXPECT_DOUBLE_EQ(slipped[19].satellites[0].values.at("L1C").value - original[19].satellites[0].values.at("L1C").value, 2.0);
  EXPECT_EQ(slipped[4].satellites[0].values.at("L1C").lli, 1);
  EXPECT_DOUBLE_EQ(slipped[19].satellites[1].values.at("L2W").value - original[19].satellites[1].values.at("L2W").value, -7.0);
}

TEST(SlipInjection, ZeroPhaseIsNotAnObservation) {
  auto e = epochs();
  e[6].satellites[0].values["L2W"].value = 0.0;  // "no phase", as some receivers write it
  EXPECT_NE(errorOf([&] { gnss::placeSlipRequests(gnss::parseSlipList("@6:G01:L2W:2"), e); }).find("no L2W"),
            std::string::npos);
  const auto slips = gnss::placeSlipRequests(gnss::parseSlipList("@5:G01:L2W:2"), e);
  gnss::applySlips(slips, e);
  EXPECT_EQ(e[6].satellites[0].values["L2W"].value, 0.0);
}

TEST(SlipInjection, RandomSlipsFollowTheirOptions) {
  const auto e = epochs();
  gnss::RandomSlipOptions o;
  o.count = 25;
  o.seed = 7;
  o.maxCycles = 4;
  const auto slips = gnss::drawRandomSlips(o, e);
  ASSERT_EQ(slips.size(), 25u);  // no both-bands: one carrier per event
  std::set<std::tuple<std::size_t, SatId, std::string>> seen;
  std::set<long> magnitudes;
  bool negative = false;
  for (const auto& s : slips) {
    EXPECT_TRUE(seen.insert({s.epochIndex, s.sat, s.signal}).second) << "two slips of one carrier at one epoch";
    EXPECT_GE(std::labs(s.cycles), 1);
    EXPECT_LE(std::labs(s.cycles), 4);
    magnitudes.insert(std::labs(s.cycles));
    negative |= s.cycles < 0;
    EXPECT_EQ(s.time, e[s.epochIndex].time);
    const auto* sat = e[s.epochIndex].find(s.sat);
    ASSERT_NE(sat, nullptr);
    EXPECT_NE(sat->find(s.signal), nullptr) << s.sat.toString() << " " << s.signal << " at " << s.epochIndex;
  }
  EXPECT_EQ(magnitudes.size(), 4u);
  EXPECT_TRUE(negative);
  // Placed slips apply like listed ones.
  auto slipped = e;
  gnss::applySlips(slips, slipped);
  EXPECT_EQ(test::observationDifferences(e, slipped, shiftOf(slips)), "");
}

TEST(SlipInjection, RandomSlipsAreTheSameForOneSeed) {
  const auto e = epochs();
  gnss::RandomSlipOptions o;
  o.count = 10;
  o.seed = 42;
  o.bothBandsProbability = 0.5;
  auto key = [](const std::vector<gnss::InjectedSlip>& slips) {
    std::string k;
    for (const auto& s : slips) k += std::to_string(s.epochIndex) + s.sat.toString() + s.signal + std::to_string(s.cycles) + ";";
    return k;
  };
  const std::string first = key(gnss::drawRandomSlips(o, e));
  EXPECT_EQ(key(gnss::drawRandomSlips(o, e)), first);
  o.seed = 43;
  EXPECT_NE(key(gnss::drawRandomSlips(o, e)), first);
}

TEST(SlipInjection, BothBandsSlipsEveryCarrierOfTheSatelliteByOneJump) {
  const auto e = epochs();
  gnss::RandomSlipOptions o;
  o.count = 12;
  o.seed = 3;
  o.bothBandsProbability = 1.0;
  const auto slips = gnss::drawRandomSlips(o, e);
  std::map<std::pair<std::size_t, SatId>, std::vector<const gnss::InjectedSlip*>> events;
  for (const auto& s : slips) events[{s.epochIndex, s.sat}].push_back(&s);
  EXPECT_EQ(events.size(), 12u);
  for (const auto& [where, carriers] : events) {
    const auto* sat = e[where.first].find(where.second);
    std::size_t phases = 0;
    for (const auto& v : sat->values) phases += gnss::isCarrierPhaseCode(v.first);
    EXPECT_EQ(carriers.size(), phases) << where.second.toString() << " at " << where.first;
    for (const auto* c : carriers) EXPECT_EQ(c->cycles, carriers.front()->cycles);
  }
}

TEST(SlipInjection, RandomSlipsKeepToTheSignalsAndTheTimeRange) {
  const auto e = epochs();
  gnss::RandomSlipOptions o;
  o.count = 8;
  o.seed = 1;
  o.signals = {"L2W"};
  o.start = kStart + 10;
  o.end = kStart + 14;
  const auto slips = gnss::drawRandomSlips(o, e);
  ASSERT_EQ(slips.size(), 8u);
  for (const auto& s : slips) {
    EXPECT_EQ(s.signal, "L2W");
    EXPECT_GE(s.epochIndex, 10u);
    EXPECT_LE(s.epochIndex, 14u);
  }
  // G01 and G02 in 5 epochs: 10 (epoch, satellite) pairs have an L2W, 11 slips are too many.
  o.count = 10;
  EXPECT_EQ(gnss::drawRandomSlips(o, e).size(), 10u);
  o.count = 11;
  EXPECT_NE(errorOf([&] { gnss::drawRandomSlips(o, e); }).find("asked for 11 random slips but only 10"),
            std::string::npos);
  o.signals = {"L7Q"};
  EXPECT_NE(errorOf([&] { gnss::drawRandomSlips(o, e); }).find("signal L7Q is not a carrier phase of the file"),
            std::string::npos);
}
