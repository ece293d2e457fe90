#pragma once
// The configuration of `slipguard solve` (DESIGN.md "Solve configuration"): input files
// (paths relative to the YAML file), the systems and signals to use, and the smoother's
// tuning. Every key except rover, base and nav has a default; an unknown key is an error
// (a misspelt key silently ignored would give a solution the user did not ask for).
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

struct SolveConfig {
  std::string path;  // the YAML file itself (for messages)

  // Inputs. rover, base and nav each take one file or a list (pieces of one session, joined in
  // time order: RinexObsReader's list constructor); rover and base are the first of their lists.
  std::string rover, base;
  std::vector<std::string> roverFiles, baseFiles;
  std::vector<std::string> nav;
  // Streams (io/stream_uri.h): rover and base may be a stream URI instead of files (then one
  // each); their format rtcm3 | ubx | rinex ("" tells it from the bytes).
  std::string roverFormat, baseFormat;
  double baseWaitS = 0.5;     // a live base: wait this long for the base epoch of a rover epoch
  double maxBaseAgeS = 30.0;  // ... else use the newest base epoch up to this old
  double streamTimeoutS = 0;  // a live rover silent this long ends the run (0: never; SIGINT ends it too)
  double streamHeaderTimeoutS = 30.0;  // for a stream's first epochs (and the base's 1005 / 1006)
  double ggaIntervalS = 0;    // NTRIP: send the latest position as GGA upstream every this many s (0: never)
  // Live outputs (io/live_output.h): tcp://[HOST]:PORT servers, each line as output_format.
  std::vector<std::string> outputs;
  std::string outputFormat = "nmea";  // nmea (GGA + RMC) | pos (solution.pos lines)
  /// A rover or base is a live stream (not a file): the window mode reads it as it comes.
  bool liveInput() const;
  // The base antenna's position: from base_position_ecef / _llh, or the base file's APPROX
  // POSITION XYZ where the config says `base_position: header` (one of them must be given: a
  // wrong datum or a forgotten antenna height should not pass unseen; graph::SessionReader
  // compares it with the base's own single-point solution).
  std::optional<Eigen::Vector3d> basePositionEcef;
  bool basePositionFromHeader = false;
  /// roverFiles, or {rover} where only that is set.
  std::vector<std::string> roverPaths() const { return roverFiles.empty() ? std::vector<std::string>{rover} : roverFiles; }
  std::vector<std::string> basePaths() const { return baseFiles.empty() ? std::vector<std::string>{base} : baseFiles; }
  // Antennas (ANTEX 1.4): receiver PCO / PCV for rover and base from `antex` (empty: none); the
  // antenna "TYPE RADOME" from the RINEX header's ANT # / TYPE unless rover_antenna / base_antenna
  // give one.
  std::string antex;
  std::string roverAntenna, baseAntenna;  // empty: the header's
  // ANTENNA: DELTA H/E/N (m: up, east, north of the ARP from the marker) of each end, replacing
  // its header's (a pole height the header does not carry; [0, 0, 0] writes the rover's ARP).
  std::optional<Eigen::Vector3d> roverDeltaHen, baseDeltaHen;
  std::string imu, cluster;                         // empty: GNSS-only
  std::vector<int> imuSelect;                       // empty: every IMU of the cluster
  std::string imuNoise;  // noise model YAML (`fuse --noise`); empty: from the log's static stretches

  // What to solve.
  std::string mode = "batch";     // batch | window
  double windowSeconds = 10.0;
  // Chunked batch (graph/chunked_run.h): a batch session longer than chunkSeconds is solved as
  // chunks of that length overlapping by overlapSeconds, stitched at the overlaps' middles.
  // 0 (chunk_s left out): 1800 epochs of the rover's interval (1800 s at 1 Hz: chunked_bench, 3 h
  // static, 270 MB peak vs 511 MB at 3600 s, the same time; 180 s at 10 Hz; 15 h at 30 s);
  // negative (overlap_s left out): a sixth of the chunk.
  double chunkSeconds = 0.0;
  double overlapSeconds = -1.0;
  std::string systems = "GECJ";  // letters of the systems to difference
  int frequencies = 2;           // 1, 2 or 3 bands per system (as rnx2rtkp -f)
  double elevationMaskDeg = 15.0;
  std::string outputDir = "out";

  // Tuning (documented in data/solve_example.yaml).
  double codeSigmaM = 0.3;          // a = b of sigma^2(el) = a^2 + b^2/sin^2(el), per receiver
  double carrierSigmaM = 0.003;
  double dopplerSigmaMps = 0.05;
  double motionQHorizontal = 1.0;   // m^2/s^3, white-noise acceleration spectral density
  double motionQVertical = 0.1;
  double maxGapSeconds = 0.0;       // a satellite missing longer than this starts a new arc (0: 1.5 x interval)
  double ratioThreshold = 3.0;
  double minSuccessRate = 0.999;
  int minFixedAmbiguities = 4;
  int minFixedPerEpoch = 4;         // an epoch is "fixed" with held DD carriers of more than this many satellites
  double maxFixedSigmaM = 0.05;     // ... and a 3D position sigma of at most this
  int maxIterations = 200;          // per solver stage; a stage that needs more is reported as not converged
  double maxImuBridgeSeconds = 30.0;  // IMU sessions: GNSS gaps up to this long get IMU-only states
  // Slips (graph/slip_stage.h).
  bool slipRepair = true;           // false: LLI, pre-screen flags and gaps only start new arcs
  double slipFalseAlarm = 1e-6;     // per tested epoch of the residual step test
  double maxSlipRepairGapSeconds = 60.0;  // re-acquisitions after longer outages are not repaired
  // Atmosphere (graph/atmosphere_model.h; batch mode; the window models neither).
  std::string ionosphere = "auto";   // auto | off | weighted | float
  std::string troposphere = "auto";  // auto | model | estimate
};

/// Reads and checks a solve configuration; throws slipguard::Error naming the file, the line
/// and the key for a missing input, an unknown key, a wrong type or a value out of range, and
/// for an input file that does not exist.
SolveConfig readSolveConfig(const std::string& path);

/// A key readSolveConfig knows (for files that carry solve keys of their own: campaign manifests).
bool isSolveConfigKey(const std::string& key);

}  // namespace slipguard::io
