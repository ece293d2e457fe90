#include "slipguard/io/solve_config.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/stream_uri.h"
#include "slipguard/io/yaml.h"

#include <filesystem>
#include <set>

namespace slipguard::io {
namespace {

long lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string inputFile(const YAML::Node& root, const std::string& key, const std::string& file) {
  const std::string path = resolveRelativeTo(file, yamlString(root, key, file));
  if (!std::filesystem::is_regular_file(path))
    throw Error("'" + key + "': file not found: " + path, file, lineOf(root[key]));
  return path;
}

// One file or a non-empty list of files, each relative to the config and existing; with
// `streams`, a stream URI instead (io/stream_uri.h; a file:// one must exist).
std::vector<std::string> inputFiles(const YAML::Node& root, const std::string& key, const std::string& file,
                                    const std::string& what, bool streams = false) {
  const YAML::Node node = root[key];
  if (!node) throw Error("missing key '" + key + "' (" + what + ")", file);
  std::vector<std::string> paths;
  if (streams && node.IsScalar() && isStreamUri(node.Scalar())) {
    StreamUri uri;
    try {
      uri = parseStreamUri(node.Scalar(), std::filesystem::path(file).parent_path().string());
    } catch (const Error& e) {
      throw Error("'" + key + "': " + e.message() + " (" + e.file() + ")", file, lineOf(node));
    }
    if (uri.kind == StreamUri::Kind::File) {
      if (!std::filesystem::is_regular_file(uri.path)) throw Error("'" + key + "': file not found: " + uri.path, file, lineOf(node));
      return {uri.path};
    }
    return {node.Scalar()};
  }
  if (node.IsScalar()) {
    paths.push_back(inputFile(root, key, file));
  } else if (node.IsSequence() && node.size() > 0) {
    for (const auto& n : node) {
      if (!n.IsScalar()) throw Error("'" + key + "': expected a file name in the list", file, lineOf(n));
      const std::string p = resolveRelativeTo(file, n.as<std::string>());
      if (!std::filesystem::is_regular_file(p)) throw Error("'" + key + "': file not found: " + p, file, lineOf(n));
      paths.push_back(p);
    }
  } else {
    throw Error("'" + key + "': expected a file or a list of files", file, lineOf(node));
  }
  return paths;
}

double positive(const YAML::Node& root, const std::string& key, const std::string& file, double fallback) {
  if (!root[key]) return fallback;
  const double v = yamlDouble(root, key, file);
  if (!(v > 0)) throw Error("'" + key + "': must be positive", file, lineOf(root[key]));
  return v;
}

int integer(const YAML::Node& root, const std::string& key, const std::string& file, int fallback, int lo, int hi) {
  if (!root[key]) return fallback;
  int v = 0;
  try {
    v = root[key].as<int>();
  } catch (const YAML::Exception&) {
    throw Error("'" + key + "': expected an integer", file, lineOf(root[key]));
  }
  if (v < lo || v > hi)
    throw Error("'" + key + "': must be in " + std::to_string(lo) + ".." + std::to_string(hi), file, lineOf(root[key]));
  return v;
}

}  // namespace

bool SolveConfig::liveInput() const {
  for (const auto& s : {rover, base})
    if (isStreamUri(s) && parseStreamUri(s).live()) return true;
  return false;
}

bool isSolveConfigKey(const std::string& key) {
  static const std::set<std::string> known{
      "rover", "base", "nav", "base_position", "base_position_ecef", "base_position_llh", "antex", "rover_antenna", "base_antenna", "rover_antenna_delta_hen",
      "base_antenna_delta_hen", "imu", "cluster", "imu_select", "imu_noise", "mode",
      "window_s", "chunk_s", "overlap_s", "systems", "frequencies", "elevation_mask_deg", "output_dir", "code_sigma_m", "carrier_sigma_m",
      "doppler_sigma_mps", "motion_q_horizontal", "motion_q_vertical", "max_gap_s", "ratio_threshold",
      "min_success_rate", "min_fixed_ambiguities", "min_fixed_per_epoch", "max_fixed_sigma_m", "max_iterations",
      "max_imu_bridge_s", "slip_repair", "slip_false_alarm", "max_slip_repair_gap_s", "rover_format", "base_format",
      "base_wait_s", "max_base_age_s", "stream_timeout_s", "stream_header_timeout_s", "gga_interval_s", "output",
      "output_format", "ionosphere", "troposphere"};
  return known.count(key) > 0;
}

SolveConfig readSolveConfig(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) throw Error("expected a YAML map of keys (rover, base, nav, ...)", path);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!isSolveConfigKey(key)) throw Error("unknown key '" + key + "'", path, lineOf(kv.first));
  }

  SolveConfig c;
  c.path = path;
  c.roverFiles = inputFiles(root, "rover", path, "the rover's RINEX observation file or list of files, or a stream", true);
  c.baseFiles = inputFiles(root, "base", path, "the base's RINEX observation file or list of files, or a stream", true);
  c.rover = c.roverFiles.front();
  c.base = c.baseFiles.front();
  c.nav = inputFiles(root, "nav", path, "broadcast navigation file or list of files");

  for (const auto& [key, field] : {std::pair{"rover_format", &c.roverFormat}, std::pair{"base_format", &c.baseFormat}}) {
    if (!root[key]) continue;
    *field = yamlString(root, key, path);
    if (*field != "rinex" && *field != "rtcm3" && *field != "ubx")
      throw Error(std::string("'") + key + "': expected rinex, rtcm3 or ubx, got '" + *field + "'", path, lineOf(root[key]));
  }
  c.baseWaitS = root["base_wait_s"] ? yamlDouble(root, "base_wait_s", path) : c.baseWaitS;
  c.maxBaseAgeS = positive(root, "max_base_age_s", path, c.maxBaseAgeS);
  c.streamTimeoutS = root["stream_timeout_s"] ? yamlDouble(root, "stream_timeout_s", path) : 0.0;
  c.streamHeaderTimeoutS = positive(root, "stream_header_timeout_s", path, c.streamHeaderTimeoutS);
  c.ggaIntervalS = root["gga_interval_s"] ? yamlDouble(root, "gga_interval_s", path) : 0.0;
  for (const auto& [key, v] : {std::pair{"base_wait_s", c.baseWaitS}, std::pair{"stream_timeout_s", c.streamTimeoutS},
                               std::pair{"gga_interval_s", c.ggaIntervalS}})
    if (!(v >= 0)) throw Error(std::string("'") + key + "': must be 0 or more", path, lineOf(root[key]));
  if (const YAML::Node n = root["output"]) {
    const auto add = [&](const YAML::Node& o) {
      if (!o.IsScalar() || o.Scalar().rfind("tcp://", 0) != 0)
        throw Error("'output': expected tcp://[HOST]:PORT servers (a list)", path, lineOf(o));
      try {
        parseStreamUri(o.Scalar());
      } catch (const Error& e) {
        throw Error("'output': " + e.message(), path, lineOf(o));
      }
      c.outputs.push_back(o.Scalar());
    };
    if (n.IsSequence())
      for (const auto& o : n) add(o);
    else add(n);
  }
  if (root["output_format"]) {
    c.outputFormat = yamlString(root, "output_format", path);
    if (c.outputFormat != "nmea" && c.outputFormat != "pos")
      throw Error("'output_format': expected nmea or pos, got '" + c.outputFormat + "'", path, lineOf(root["output_format"]));
  }
  if (root["antex"]) c.antex = inputFile(root, "antex", path);
  for (const auto& [key, field] : {std::pair{"rover_antenna", &c.roverAntenna}, std::pair{"base_antenna", &c.baseAntenna}}) {
    if (!root[key]) continue;
    *field = yamlString(root, key, path);
    if (field->find_first_not_of(" \t") == std::string::npos)
      throw Error(std::string("'") + key + "': give the antenna as \"TYPE RADOME\" (as in ANT # / TYPE)", path,
                  lineOf(root[key]));
  }
  if ((!c.roverAntenna.empty() || !c.baseAntenna.empty()) && c.antex.empty())
    throw Error("rover_antenna / base_antenna need an antex: file to look the antenna up in", path);
  for (const auto& [key, field] : {std::pair{"rover_antenna_delta_hen", &c.roverDeltaHen},
                                   std::pair{"base_antenna_delta_hen", &c.baseDeltaHen}}) {
    if (!root[key]) continue;
    *field = yamlVector3(root, key, path);
    if (!(field->value().cwiseAbs().maxCoeff() < 100.0))
      throw Error(std::string("'") + key + "': the antenna offset [up, east, north] must be under 100 m", path,
                  lineOf(root[key]));
  }

  const int basePositionKeys = (root["base_position"] ? 1 : 0) + (root["base_position_ecef"] ? 1 : 0) + (root["base_position_llh"] ? 1 : 0);
  if (basePositionKeys > 1)
    throw Error("give one of base_position_ecef, base_position_llh and base_position: header, not several", path);
  if (basePositionKeys == 0)
    throw Error("the base position is not given: add base_position_ecef: [x, y, z] or base_position_llh: [lat_deg, "
                "lon_deg, h_m] (the base's surveyed marker; its ANTENNA: DELTA H/E/N is added), or base_position: header to use the base "
                "file's APPROX POSITION XYZ",
                path);
  if (root["base_position"]) {
    const YAML::Node n = root["base_position"];
    if (!n.IsScalar() || n.as<std::string>() != "header")
      throw Error("'base_position': the only value is 'header' (the base file's APPROX POSITION XYZ); give "
                  "coordinates as base_position_ecef or base_position_llh",
                  path, lineOf(n));
    c.basePositionFromHeader = true;
  }
  if (root["base_position_ecef"]) c.basePositionEcef = yamlVector3(root, "base_position_ecef", path);
  if (root["base_position_llh"]) {
    const Eigen::Vector3d llh = yamlVector3(root, "base_position_llh", path);
    if (std::abs(llh[0]) > 90 || std::abs(llh[1]) > 360)
      throw Error("'base_position_llh': latitude/longitude out of range", path, lineOf(root["base_position_llh"]));
    c.basePositionEcef = geodeticToEcef({llh[0] * constants::kDegToRad, llh[1] * constants::kDegToRad, llh[2]});
  }
  if (c.basePositionEcef) {
    // On the Earth: within 100 km of the ellipsoid surface.
    const double h = ecefToGeodetic(*c.basePositionEcef).h;
    if (!(std::abs(h) < 1e5))
      throw Error("base position is not on the Earth (ellipsoidal height " + std::to_string(h) + " m)", path);
  }

  if (root["imu"]) c.imu = inputFile(root, "imu", path);
  if (root["cluster"]) c.cluster = inputFile(root, "cluster", path);
  if (root["imu_noise"]) c.imuNoise = inputFile(root, "imu_noise", path);
  if (c.imu.empty() != c.cluster.empty())
    throw Error("give both 'imu' (the IMU log) and 'cluster' (its cluster.yaml), or neither", path,
                lineOf(root[c.imu.empty() ? "cluster" : "imu"]));
  if (root["imu_select"]) {
    const YAML::Node s = root["imu_select"];
    if (!s.IsSequence()) throw Error("'imu_select': expected a list of IMU ids", path, lineOf(s));
    for (const auto& id : s) c.imuSelect.push_back(id.as<int>());
  }
  if (root["mode"]) {
    c.mode = yamlString(root, "mode", path);
    if (c.mode != "batch" && c.mode != "window")
      throw Error("'mode': expected batch or window, got '" + c.mode + "'", path, lineOf(root["mode"]));
  }
  c.windowSeconds = positive(root, "window_s", path, c.windowSeconds);
  if (root["ionosphere"]) {
    c.ionosphere = yamlString(root, "ionosphere", path);
    if (c.ionosphere != "auto" && c.ionosphere != "off" && c.ionosphere != "weighted" && c.ionosphere != "float")
      throw Error("'ionosphere': expected auto, off, weighted or float, got '" + c.ionosphere + "'", path, lineOf(root["ionosphere"]));
  }
  if (root["troposphere"]) {
    c.troposphere = yamlString(root, "troposphere", path);
    if (c.troposphere != "auto" && c.troposphere != "model" && c.troposphere != "estimate")
      throw Error("'troposphere': expected auto, model or estimate, got '" + c.troposphere + "'", path, lineOf(root["troposphere"]));
  }
  c.chunkSeconds = positive(root, "chunk_s", path, c.chunkSeconds);
  if (root["overlap_s"]) {
    c.overlapSeconds = yamlDouble(root, "overlap_s", path);
    if (!(c.overlapSeconds >= 0))
      throw Error("'overlap_s': must be 0 or more", path, lineOf(root["overlap_s"]));
    // The chunks advance by chunk_s - overlap_s: an overlap as long as the chunk never advances.
    if (root["chunk_s"] && !(c.overlapSeconds < c.chunkSeconds))
      throw Error("'overlap_s' (" + std::to_string(c.overlapSeconds) + " s) must be shorter than 'chunk_s' (" +
                      std::to_string(c.chunkSeconds) + " s)",
                  path, lineOf(root["overlap_s"]));
  }
  if (root["systems"]) {
    const YAML::Node s = root["systems"];
    if (!s.IsSequence() || s.size() == 0) throw Error("'systems': expected a list such as [G, E, C, J]", path, lineOf(s));
    c.systems.clear();
    for (const auto& n : s) {
      const std::string sys = n.as<std::string>();
      if (sys.size() != 1 || std::string("GRECJ").find(sys[0]) == std::string::npos)
        throw Error("'systems': unknown system '" + sys + "' (G, R, E, C, J)", path, lineOf(n));
      c.systems += sys;
    }
  }
  c.frequencies = integer(root, "frequencies", path, c.frequencies, 1, 3);
  if (root["elevation_mask_deg"]) {
    c.elevationMaskDeg = yamlDouble(root, "elevation_mask_deg", path);
    if (c.elevationMaskDeg < 0 || c.elevationMaskDeg >= 90)
      throw Error("'elevation_mask_deg': must be in [0, 90)", path, lineOf(root["elevation_mask_deg"]));
  }
  if (root["output_dir"]) c.outputDir = resolveRelativeTo(path, yamlString(root, "output_dir", path));
  else c.outputDir = resolveRelativeTo(path, c.outputDir);

  c.codeSigmaM = positive(root, "code_sigma_m", path, c.codeSigmaM);
  c.carrierSigmaM = positive(root, "carrier_sigma_m", path, c.carrierSigmaM);
  c.dopplerSigmaMps = positive(root, "doppler_sigma_mps", path, c.dopplerSigmaMps);
  c.motionQHorizontal = positive(root, "motion_q_horizontal", path, c.motionQHorizontal);
  c.motionQVertical = positive(root, "motion_q_vertical", path, c.motionQVertical);
  if (root["max_gap_s"]) c.maxGapSeconds = positive(root, "max_gap_s", path, 0.0);
  c.ratioThreshold = positive(root, "ratio_threshold", path, c.ratioThreshold);
  if (c.ratioThreshold < 1.0)
    throw Error("'ratio_threshold': must be at least 1 (second-best / best is never below 1)", path,
                lineOf(root["ratio_threshold"]));
  c.minSuccessRate = positive(root, "min_success_rate", path, c.minSuccessRate);
  if (c.minSuccessRate >= 1.0)
    throw Error("'min_success_rate': must be below 1", path, lineOf(root["min_success_rate"]));
  c.minFixedAmbiguities = integer(root, "min_fixed_ambiguities", path, c.minFixedAmbiguities, 1, 1000);
  c.minFixedPerEpoch = integer(root, "min_fixed_per_epoch", path, c.minFixedPerEpoch, 1, 100);
  c.maxFixedSigmaM = positive(root, "max_fixed_sigma_m", path, c.maxFixedSigmaM);
  c.maxIterations = integer(root, "max_iterations", path, c.maxIterations, 1, 10000);
  if (root["max_imu_bridge_s"]) {
    c.maxImuBridgeSeconds = yamlDouble(root, "max_imu_bridge_s", path);
    if (!(c.maxImuBridgeSeconds >= 0))
      throw Error("'max_imu_bridge_s': must be 0 (no IMU-only states) or more", path, lineOf(root["max_imu_bridge_s"]));
  }
  if (const YAML::Node n = root["slip_repair"]) {
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false"))
      throw Error("'slip_repair': expected true or false", path, lineOf(n));
    c.slipRepair = n.Scalar() == "true";
  }
  c.slipFalseAlarm = positive(root, "slip_false_alarm", path, c.slipFalseAlarm);
  if (c.slipFalseAlarm >= 0.5) throw Error("'slip_false_alarm': must be below 0.5", path, lineOf(root["slip_false_alarm"]));
  if (root["max_slip_repair_gap_s"]) {
    c.maxSlipRepairGapSeconds = yamlDouble(root, "max_slip_repair_gap_s", path);
    if (!(c.maxSlipRepairGapSeconds >= 0))
      throw Error("'max_slip_repair_gap_s': must be 0 (no re-acquisition repaired) or more", path,
                  lineOf(root["max_slip_repair_gap_s"]));
  }
  return c;
}

}  // namespace slipguard::io
