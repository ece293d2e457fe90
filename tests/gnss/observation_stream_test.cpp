// gnss::ObservationStream on recorded streams (a file is a stream that ends): a real u-blox log
// and our RTCM 3 of nagoya_static, told apart by their first bytes, decode incrementally to the
// same epochs as the whole-file decoders (UBX: every epoch; RTCM 3: every epoch, handed over at
// its last MSM); the header comes from the first two epochs; bytes that are neither are a clear
// error.
#include "test_support.h"

#include "slipguard/gnss/observation_stream.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rtcm3_encoder.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/ubx_reader.h"

#include <random>

namespace slipguard::gnss {
namespace {

std::vector<ObservationEpoch> drain(ObservationSource& s) {
  std::vector<ObservationEpoch> out;
  for (ObservationEpoch e; s.next(e);) out.push_back(e);
  return out;
}

void expectSameEpochs(const std::vector<ObservationEpoch>& a, const std::vector<ObservationEpoch>& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t values = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].time, b[i].time) << i;
    ASSERT_EQ(a[i].satellites.size(), b[i].satellites.size()) << a[i].time.toString(1);
    for (std::size_t k = 0; k < a[i].satellites.size(); ++k) {
      const auto& x = a[i].satellites[k];
      const auto& y = b[i].satellites[k];
      ASSERT_EQ(x.sat, y.sat);
      ASSERT_EQ(x.values.size(), y.values.size());
      for (const auto& [code, v] : x.values) {
        const auto it = y.values.find(code);
        ASSERT_NE(it, y.values.end()) << code;
        EXPECT_EQ(v.value, it->second.value) << code;
        EXPECT_EQ(v.lli, it->second.lli) << code;
        ++values;
      }
    }
  }
  std::cout << "[ measured ] " << a.size() << " epochs, " << values << " values equal\n";
}

TEST(ObservationStream, UbxLogAsAStreamEqualsTheFileDecode) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const UbxLog whole = readUbxFile(ubx, &warnings);
  auto source = openObservationSource({ubx}, {}, warnings);  // a plain path: told by its first bytes
  auto* stream = dynamic_cast<ObservationStream*>(source.get());
  ASSERT_NE(stream, nullptr);
  EXPECT_EQ(source->header().interval, 0.25);  // 4 Hz, from the first two epochs
  EXPECT_FALSE(source->header().types.at('G').empty());
  expectSameEpochs(drain(*source), whole.epochs);
  EXPECT_EQ(stream->stats().format, "ubx");
  EXPECT_EQ(stream->stats().frames, whole.stream.frames);
  EXPECT_EQ(stream->navigation().kepler.size(), whole.nav.kepler.size());
  EXPECT_FALSE(source->arrivalOfLast());  // a file: no arrival times
}

TEST(ObservationStream, RtcmFileAsAStreamEqualsTheFileDecode) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const std::string dir = test::scratchDir();
  RinexObsReader reader(nagoya + "/base.obs");
  Rtcm3MsmEncoder encoder;
  std::vector<std::uint8_t> bytes;
  Rtcm3BasePosition base;
  base.ecef = reader.header().approxPosition;
  for (const auto& m : {encodeRtcm3BasePosition(base, true)}) {
    const auto f = makeRtcm3Frame(m);
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  for (ObservationEpoch e; reader.next(e);)
    for (const auto& m : encoder.encode(e)) {
      const auto f = makeRtcm3Frame(m);
      bytes.insert(bytes.end(), f.begin(), f.end());
    }
  test::writeFile(dir + "/base.rtcm3", std::string(bytes.begin(), bytes.end()));
  WarningLog warnings;
  warnings.setSink(nullptr);
  const Rtcm3Log whole = decodeRtcm3Bytes(bytes, "base.rtcm3", reader.header().firstObservation);
  ObservationStreamOptions options;
  options.approximate = reader.header().firstObservation;
  options.needPosition = true;
  auto source = openObservationSource({"file://" + dir + "/base.rtcm3"}, options, warnings);
  EXPECT_EQ(source->header().interval, 1.0);
  EXPECT_LT((source->header().approxPosition - base.ecef).norm(), 1e-3);  // 1006 at 0.1 mm
  expectSameEpochs(drain(*source), whole.epochs);
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();
}

TEST(ObservationStream, BytesThatAreNeitherAreAClearError) {
  const std::string dir = test::scratchDir();
  std::mt19937 random(7);
  std::string noise(70000, '\0');
  for (auto& c : noise) c = static_cast<char>(random() & 0xFF);
  noise[0] = static_cast<char>(0xD3);  // looks like RTCM at first
  test::writeFile(dir + "/noise.bin", noise);
  WarningLog warnings;
  warnings.setSink(nullptr);
  try {
    auto source = openObservationSource({dir + "/noise.bin"}, {}, warnings);
    source->header();
    ADD_FAILURE() << "noise was read";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("cannot tell the format of the stream"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/short.bin", noise.substr(0, 100));
  try {
    auto source = openObservationSource({dir + "/short.bin"}, {}, warnings);
    source->header();
    ADD_FAILURE() << "noise was read";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("the stream ended before its first observation epoch"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipguard::gnss
