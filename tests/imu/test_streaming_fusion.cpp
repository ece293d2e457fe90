// StreamingClusterFusion (imu/streaming_fusion.h) against the whole-log ClusterFusion on
// sim_drive_a with faults in it (IMU 2 frozen for 10 s, a 2 deg/s gyro bias step on IMU 1, a
// 1 s dropout of IMU 3): fed a row at a time and fused in blocks, it gives the whole-log
// fusion's output exactly when both use the same parameters, and within a small fraction of the
// noise when its parameters come from the leading stretch.
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/imu/streaming_fusion.h"
#include "test_support.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace slipguard::imu {
namespace {
namespace fs = std::filesystem;

// sim_drive_a's log with the faults above, and its cluster files, in a scratch folder.
std::string faultyLog(const std::string& simDir, const std::string& dir) {
  for (const char* f : {"cluster.yaml", "calib_imu0.yaml", "calib_imu1.yaml", "calib_imu2.yaml", "calib_imu3.yaml"})
    fs::copy_file(simDir + "/" + f, dir + "/" + f, fs::copy_options::overwrite_existing);
  std::ifstream in(simDir + "/imu.csv");
  std::ofstream out(dir + "/imu.csv");
  std::vector<std::string> frozen;
  double t0 = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("gpst", 0) == 0) {
      out << line << '\n';
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) f.push_back(field);
    const double t = std::stod(f[0]);
    if (t0 < 0) t0 = t;
    const double s = t - t0;
    if (f[1] == "3" && s >= 200.0 && s < 201.0) continue;  // dropout
    if (f[1] == "2" && s >= 95.0 && s < 105.0) {           // frozen
      if (frozen.empty()) frozen = f;
      for (int i = 2; i < 8; ++i) f[i] = frozen[i];
    }
    if (f[1] == "1" && s >= 150.0) f[4] = std::to_string(std::stol(f[4]) + 131);  // +2 deg/s on z
    for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
    out << '\n';
  }
  return dir + "/imu.csv";
}

// The log pushed a row at a time, fused as it goes (as the window reads it).
std::vector<ImuSample> streamed(StreamingClusterFusion& fusion, const std::string& log, WarningLog& w) {
  ImuLogReader reader(log, w);
  std::vector<ImuSample> out;
  ImuSample row;
  for (std::size_t n = 1; reader.next(row); ++n) {
    fusion.push(row, w);
    if (n % 137 == 0) fusion.fuseSettled(out, w);
  }
  fusion.finish(w);
  fusion.fuseSettled(out, w);
  EXPECT_TRUE(fusion.drained());
  return out;
}

struct Difference {
  std::size_t compared = 0, missing = 0;
  double gyro = 0, accel = 0;  // largest |streamed - whole| per axis
  double gyroSq = 0, accelSq = 0;
  double gyroRms() const { return std::sqrt(gyroSq / (3.0 * static_cast<double>(compared))); }
  double accelRms() const { return std::sqrt(accelSq / (3.0 * static_cast<double>(compared))); }
};

Difference compare(const std::vector<ImuSample>& s, const FusionResult& whole) {
  Difference d;
  std::size_t j = 0;
  for (std::size_t k = 0; k < whole.epochs.size(); ++k) {
    if (!whole.valid[k]) continue;
    if (j >= s.size() || s[j].time != whole.epochs[k]) {
      ++d.missing;
      continue;
    }
    d.gyro = std::max(d.gyro, (s[j].gyro - whole.gyro[k]).cwiseAbs().maxCoeff());
    d.accel = std::max(d.accel, (s[j].accel - whole.accel[k]).cwiseAbs().maxCoeff());
    d.gyroSq += (s[j].gyro - whole.gyro[k]).squaredNorm();
    d.accelSq += (s[j].accel - whole.accel[k]).squaredNorm();
    ++d.compared, ++j;
  }
  d.missing += s.size() - j;
  return d;
}

class StreamingFusion : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = test::sharedData("sim_drive_a");
    if (sim_.empty()) GTEST_SKIP() << "shared data sim_drive_a not found";
    scratch_ = test::scratchDir();
    log_ = faultyLog(sim_, scratch_);
    cluster_ = readClusterDescription(scratch_ + "/cluster.yaml");
    quiet_.setSink(nullptr);
    wholeWarnings_.setSink(nullptr);
    const ImuLog log = readImuLog(log_, quiet_);
    whole_ = ClusterFusion(cluster_, {}).fuseLog(log, wholeWarnings_);
    boards_ = toBoardFrame(cluster_, log, quiet_);
  }
  StreamingClusterFusion make(double leadingS, double chunkS = 2.0) {
    StreamingFusionOptions o;
    o.leadingS = leadingS;
    o.chunkS = chunkS;
    return StreamingClusterFusion(cluster_, o, log_);
  }
  std::string sim_, scratch_, log_;
  ClusterDescription cluster_;
  WarningLog quiet_, wholeWarnings_;
  FusionResult whole_;
  std::map<int, std::vector<BoardSample>> boards_;
};

TEST_F(StreamingFusion, WithTheWholeLogAsLeadingStretchItEqualsTheWholeLogFusion) {
  ASSERT_GE(whole_.faults.size(), 3u);  // stuck, bias step, and the test's own
  StreamingClusterFusion fusion = make(1e6, 0.7);  // the parameters of the whole log
  WarningLog w;
  w.setSink(nullptr);
  const Difference d = compare(streamed(fusion, log_, w), whole_);
  EXPECT_EQ(d.missing, 0u);
  EXPECT_GT(d.compared, 36000u);
  EXPECT_LT(d.gyro, 1e-12);
  EXPECT_LT(d.accel, 1e-12);
  EXPECT_EQ(fusion.faults(), whole_.faults.size());
  for (const auto& [category, n] : wholeWarnings_.counts()) EXPECT_EQ(w.count(category), n) << category;
}

// With a 60 s leading stretch the parameters are the stretch's: the streamed output equals the
// whole-log fusion run with those parameters, and is within a few percent of the fused noise
// (rms) of the whole-log fusion with its own.
TEST_F(StreamingFusion, LeadingStretchParametersGiveTheSameFusionAsOnePassWithThem) {
  StreamingClusterFusion fusion = make(60.0);
  WarningLog w;
  w.setSink(nullptr);
  const std::vector<ImuSample> s = streamed(fusion, log_, w);
  const FusionResult& lead = fusion.leading();
  EXPECT_NE(lead.gyroWeight.at(0), whole_.gyroWeight.at(0));

  FusionResult onePass = whole_;  // its epochs and resampled IMUs, the stretch's parameters
  onePass.gyroWeight = lead.gyroWeight;
  onePass.accelWeight = lead.accelWeight;
  onePass.noise = lead.noise;
  onePass.positionM = lead.positionM;
  onePass.consistencyNoise = lead.consistencyNoise;
  onePass.gyro.clear(), onePass.accel.clear(), onePass.valid.clear(), onePass.usedCount.clear();
  FusionState state;
  WarningLog ignored;
  ignored.setSink(nullptr);
  ClusterFusion(cluster_, {}).fuseEpochs(onePass, 0, onePass.epochs.size(), state, ignored);
  const Difference same = compare(s, onePass);
  EXPECT_EQ(same.missing, 0u);
  EXPECT_LT(same.gyro, 1e-12);
  EXPECT_LT(same.accel, 1e-12);
  EXPECT_EQ(fusion.faults(), onePass.faults.size());

  // Against the whole log's own parameters, in units of the fused per-sample noise (1.5e-3 rad/s
  // gyro, 1.7e-2 m/s^2 accel: four MPU6050s at 100 Hz): the weights differ by ~1 %, which also
  // moves the centroid the accelerometers are moved to. Measured rms 0.3 % (gyro) and 3.0 %
  // (accel) of the noise, at most 9 % and 18 %.
  const Difference near = compare(s, whole_);
  std::printf("streamed (60 s leading stretch) vs whole-log fusion: rms gyro %.2e rad/s, accel %.2e m/s^2; "
              "at most %.2e, %.2e\n", near.gyroRms(), near.accelRms(), near.gyro, near.accel);
  EXPECT_EQ(near.missing, 0u);
  EXPECT_LT(near.gyroRms(), 0.01 * 1.5e-3);
  EXPECT_LT(near.accelRms(), 0.04 * 1.7e-2);
  EXPECT_LT(near.gyro, 0.25 * 1.5e-3);   // the largest where an IMU is out (its stand-in)
  EXPECT_LT(near.accel, 0.25 * 1.7e-2);
}

TEST_F(StreamingFusion, ALogShorterThanTheLeadingStretchIsFusedAtItsEnd) {
  StreamingClusterFusion fusion = make(60.0);
  WarningLog w;
  w.setSink(nullptr);
  ImuLogReader reader(log_, w);
  std::vector<ImuSample> out;
  ImuSample row;
  while (reader.next(row) && row.time - whole_.epochs.front() < 20.0) fusion.push(row, w);
  fusion.fuseSettled(out, w);
  EXPECT_FALSE(fusion.started());
  EXPECT_TRUE(out.empty());
  fusion.finish(w);
  fusion.fuseSettled(out, w);
  EXPECT_TRUE(fusion.started());
  EXPECT_NEAR(static_cast<double>(out.size()), 2000.0, 2.0);
  EXPECT_THROW(fusion.push(row, w), std::logic_error);
}

}  // namespace
}  // namespace slipguard::imu
