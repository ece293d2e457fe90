// The solve configuration's stream keys: rover / base as URIs (a file:// one must exist, a
// live one is not looked for), formats, the base's wait and age, outputs; each wrong value named.
#include "slipguard/core/error.h"
#include "slipguard/io/solve_config.h"
#include "test_support.h"

namespace slipguard::io {
namespace {

std::string errorOf(const std::string& path) {
  try {
    readSolveConfig(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SolveConfigStreams, UrisFormatsAndOutputs) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/brdc.nav", "x");
  test::writeFile(dir + "/base.rtcm3", "x");
  const std::string common = "nav: brdc.nav\nbase_position: header\nmode: window\n";
  test::writeFile(dir + "/a.yaml", common +
                                       "rover: ntrip://u:p@127.0.0.1:2101/ROVER\nbase: file://base.rtcm3\n"
                                       "rover_format: rtcm3\nbase_wait_s: 0.2\nmax_base_age_s: 10\n"
                                       "stream_timeout_s: 5\ngga_interval_s: 10\noutput: [tcp://:9000, tcp://127.0.0.1:9001]\n"
                                       "output_format: pos\n");
  const SolveConfig c = readSolveConfig(dir + "/a.yaml");
  EXPECT_EQ(c.rover, "ntrip://u:p@127.0.0.1:2101/ROVER");
  EXPECT_EQ(c.base, dir + "/base.rtcm3");
  EXPECT_EQ(c.roverFormat, "rtcm3");
  EXPECT_EQ(c.baseFormat, "");
  EXPECT_DOUBLE_EQ(c.baseWaitS, 0.2);
  EXPECT_DOUBLE_EQ(c.maxBaseAgeS, 10);
  EXPECT_DOUBLE_EQ(c.streamTimeoutS, 5);
  EXPECT_DOUBLE_EQ(c.ggaIntervalS, 10);
  EXPECT_EQ(c.outputs, (std::vector<std::string>{"tcp://:9000", "tcp://127.0.0.1:9001"}));
  EXPECT_EQ(c.outputFormat, "pos");
  EXPECT_TRUE(c.liveInput());

  const auto bad = [&](const std::string& name, const std::string& text) {
    test::writeFile(dir + "/" + name, common + text);
    return errorOf(dir + "/" + name);
  };
  EXPECT_NE(bad("b.yaml", "rover: ntrip://h/\nbase: base.rtcm3\n").find("'rover': an NTRIP source needs a mountpoint"),
            std::string::npos);
  EXPECT_NE(bad("c.yaml", "rover: file://missing.rtcm3\nbase: base.rtcm3\n").find("'rover': file not found"),
            std::string::npos);
  EXPECT_NE(bad("d.yaml", "rover: tcp://h:1\nbase: base.rtcm3\nrover_format: sbf\n").find("'rover_format': expected rinex, rtcm3 or ubx"),
            std::string::npos);
  EXPECT_NE(bad("e.yaml", "rover: tcp://h:1\nbase: base.rtcm3\noutput: [udp://:1]\n").find("'output': expected tcp://"),
            std::string::npos);
  EXPECT_NE(bad("f.yaml", "rover: tcp://h:1\nbase: base.rtcm3\noutput_format: kml\n").find("'output_format'"),
            std::string::npos);
  EXPECT_NE(bad("g.yaml", "rover: tcp://h:1\nbase: base.rtcm3\nbase_wait_s: -1\n").find("'base_wait_s': must be 0 or more"),
            std::string::npos);
  test::writeFile(dir + "/h.yaml", common + "rover: base.rtcm3\nbase: base.rtcm3\n");
  EXPECT_FALSE(readSolveConfig(dir + "/h.yaml").liveInput());  // recorded streams are files
}

}  // namespace
}  // namespace slipguard::io
