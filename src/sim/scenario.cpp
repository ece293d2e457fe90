#include "slipguard/sim/scenario.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/types.h"
#include "slipguard/io/yaml.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

namespace slipguard::sim {
namespace {

using constants::kDegToRad;

long lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// Keys that may appear at each level: an unknown key is almost always a typo, so it is an error.
void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where,
               const std::string& file) {
  if (!node.IsMap()) throw Error(where + ": expected a mapping", file, lineOf(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) throw Error(where + ": unknown key '" + key + "'", file, lineOf(kv.first));
  }
}

double optDouble(const YAML::Node& n, const std::string& key, double fallback, const std::string& file) {
  return n[key] ? io::yamlDouble(n, key, file) : fallback;
}

bool optBool(const YAML::Node& n, const std::string& key, bool fallback, const std::string& file) {
  if (!n[key]) return fallback;
  try {
    return n[key].as<bool>();
  } catch (const YAML::Exception&) {
    throw Error("'" + key + "': expected true or false", file, lineOf(n[key]));
  }
}

GpsTime parseStartTime(const YAML::Node& root, const std::string& file) {
  if (root["start_gpst"]) return GpsTime::parse(io::yamlString(root, "start_gpst", file));
  const std::string text = io::yamlString(root, "start_time", file);
  CalendarTime c;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d-%d-%d %d:%d:%lf%c", &c.year, &c.month, &c.day, &c.hour, &c.minute, &c.second,
                  &extra) != 6 ||
      c.month < 1 || c.month > 12 || c.day < 1 || c.day > 31 || c.hour < 0 || c.hour > 23 || c.minute < 0 ||
      c.minute > 59 || c.second < 0 || c.second >= 60)
    throw Error("start_time: expected \"YYYY-MM-DD hh:mm:ss\" (GPST), got '" + text + "'", file,
                lineOf(root["start_time"]));
  return GpsTime::fromCalendar(c);
}

TrajectorySegment parseSegment(const YAML::Node& n, double& currentSpeed, double& currentYawRate,
                               std::vector<TrajectorySegment>& out, const std::string& file) {
  checkKeys(n, {"type", "duration_s", "speed_mps", "yaw_rate_dps", "angle_deg", "blend_s", "label"}, "trajectory segment",
            file);
  const std::string type = io::yamlString(n, "type", file);
  TrajectorySegment s;
  s.label = n["label"] ? n["label"].as<std::string>() : type + " (line " + std::to_string(lineOf(n)) + ")";
  s.duration_s = io::yamlDouble(n, "duration_s", file);
  if (!(s.duration_s > 0.0)) throw Error("trajectory: duration_s must be > 0", file, lineOf(n["duration_s"]));
  s.blend_s = optDouble(n, "blend_s", s.duration_s, file);
  if (s.blend_s < 0.0 || s.blend_s > s.duration_s)
    throw Error("trajectory: blend_s must be between 0 and duration_s", file, lineOf(n["blend_s"]));
  auto requireZeroYaw = [&] {
    if (currentYawRate != 0.0)
      throw Error("trajectory: a '" + type + "' segment must follow one that ends at zero heading rate", file, lineOf(n));
  };
  if (type == "static" || type == "stop") {
    s.kind = TrajectorySegment::Kind::Blend;
    s.speed_mps = 0.0;
    s.yaw_rate_rps = 0.0;
  } else if (type == "straight") {
    s.kind = TrajectorySegment::Kind::Blend;
    s.speed_mps = optDouble(n, "speed_mps", currentSpeed, file);
    s.yaw_rate_rps = 0.0;
  } else if (type == "segment") {
    s.kind = TrajectorySegment::Kind::Blend;
    s.speed_mps = optDouble(n, "speed_mps", currentSpeed, file);
    s.yaw_rate_rps = optDouble(n, "yaw_rate_dps", currentYawRate / kDegToRad, file) * kDegToRad;
  } else if (type == "turn") {
    requireZeroYaw();
    s.kind = TrajectorySegment::Kind::Turn;
    s.speed_mps = optDouble(n, "speed_mps", currentSpeed, file);
    s.turn_angle_rad = io::yamlDouble(n, "angle_deg", file) * kDegToRad;
  } else if (type == "figure_eight") {
    // Two opposite full turns, each over half the duration: a figure-eight-like loop.
    requireZeroYaw();
    TrajectorySegment first;
    first.kind = TrajectorySegment::Kind::Turn;
    first.duration_s = 0.5 * s.duration_s;
    first.speed_mps = optDouble(n, "speed_mps", currentSpeed, file);
    first.blend_s = std::min(s.blend_s, first.duration_s);
    first.turn_angle_rad = 2.0 * constants::kPi;
    first.label = s.label + " (first loop)";
    out.push_back(first);
    s.kind = TrajectorySegment::Kind::Turn;
    s.duration_s = first.duration_s;
    s.speed_mps = first.speed_mps;
    s.blend_s = 0.0;
    s.turn_angle_rad = -2.0 * constants::kPi;
    s.label += " (second loop)";
    currentSpeed = s.speed_mps;
  } else {
    throw Error("trajectory: unknown segment type '" + type +
                    "' (expected static, stop, straight, turn, figure_eight or segment)",
                file, lineOf(n["type"]));
  }
  if (s.speed_mps < 0.0) throw Error("trajectory: speed_mps must be >= 0", file, lineOf(n));
  if (s.blend_s == 0.0 && s.speed_mps != currentSpeed)
    throw Error("trajectory: changing the speed needs blend_s > 0", file, lineOf(n));
  currentSpeed = s.speed_mps;
  currentYawRate = s.kind == TrajectorySegment::Kind::Turn ? 0.0 : s.yaw_rate_rps;
  return s;
}

// 300, not 300.000000, in messages.
std::string shortNumber(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

// board.faults: after the IMUs (ids are checked against them) and the duration (start times).
// Units as a datasheet gives them: deg/h for the gyro, mg (1 mg = 9.80665e-3 m/s^2) for the accel.
void parseFaults(const YAML::Node& n, BoardSpec& board, double duration_s, const std::string& file) {
  if (!n.IsSequence()) throw Error("board.faults: expected a list", file, lineOf(n));
  std::set<int> ids, stuck;
  for (const SimulatedImu& imu : board.imus) ids.insert(imu.id);
  for (const auto& f : n) {
    checkKeys(f, {"imu", "start_s", "type", "gyro_dph", "accel_mg"}, "board.faults entry", file);
    ImuFaultSpec fault;
    const double id = io::yamlDouble(f, "imu", file);
    if (id != std::floor(id) || !ids.count(static_cast<int>(id))) {
      std::string known;
      for (int i : ids) known += (known.empty() ? "" : ", ") + std::to_string(i);
      throw Error("board.faults: no IMU with id " + f["imu"].as<std::string>() + " on the board (ids: " + known + ")", file,
                  lineOf(f["imu"]));
    }
    fault.imu = static_cast<int>(id);
    fault.start_s = io::yamlDouble(f, "start_s", file);
    if (!(fault.start_s >= 0.0 && fault.start_s < duration_s))
      throw Error("board.faults: start_s must be in [0, duration_s) = [0, " + shortNumber(duration_s) + "), got " +
                      f["start_s"].as<std::string>(),
                  file, lineOf(f["start_s"]));
    const std::string type = io::yamlString(f, "type", file);
    if (type == "stuck") {
      fault.type = ImuFaultSpec::Type::Stuck;
      if (f["gyro_dph"] || f["accel_mg"]) throw Error("board.faults: a 'stuck' fault takes no gyro_dph or accel_mg", file, lineOf(f));
      if (!stuck.insert(fault.imu).second)
        throw Error("board.faults: IMU " + std::to_string(fault.imu) + " is already stuck", file, lineOf(f));
    } else if (type == "bias_step") {
      fault.type = ImuFaultSpec::Type::BiasStep;
      if (f["gyro_dph"]) fault.gyro_step_rps = io::yamlVector3(f, "gyro_dph", file) * (kDegToRad / 3600.0);
      if (f["accel_mg"]) fault.accel_step_mps2 = io::yamlVector3(f, "accel_mg", file) * (1e-3 * constants::kStandardGravity);
      if (fault.gyro_step_rps.isZero() && fault.accel_step_mps2.isZero())
        throw Error("board.faults: a 'bias_step' needs a non-zero gyro_dph or accel_mg", file, lineOf(f));
    } else {
      throw Error("board.faults: unknown fault type '" + type + "' (expected stuck or bias_step)", file, lineOf(f["type"]));
    }
    board.faults.push_back(fault);
  }
}

void parseBoard(const YAML::Node& n, BoardSpec& board, double duration_s, const std::string& file) {
  checkKeys(n, {"rate_hz", "error_model", "max_timing_offset_s", "lever_arm_antenna_m", "imus", "layout", "faults"}, "board",
            file);
  board.rate_hz = optDouble(n, "rate_hz", board.rate_hz, file);
  if (!(board.rate_hz > 0.0 && board.rate_hz <= 10000.0)) throw Error("board.rate_hz must be in (0, 10000]", file, lineOf(n));
  const double ticks = 1e6 / board.rate_hz;
  if (std::abs(ticks - std::round(ticks)) > 1e-9)
    throw Error("board.rate_hz must divide one second into whole microseconds", file, lineOf(n["rate_hz"]));
  board.error_model = optBool(n, "error_model", board.error_model, file);
  board.max_timing_offset_s = optDouble(n, "max_timing_offset_s", board.max_timing_offset_s, file);
  if (board.max_timing_offset_s < 0.0 || board.max_timing_offset_s >= 1.0 / board.rate_hz)
    throw Error("board.max_timing_offset_s must be in [0, one sample interval)", file, lineOf(n));
  if (n["lever_arm_antenna_m"]) board.lever_arm_antenna_m = io::yamlVector3(n, "lever_arm_antenna_m", file);
  if (n["imus"] && n["layout"]) throw Error("board: give either 'imus' or 'layout', not both", file, lineOf(n));
  if (n["imus"]) {
    if (!n["imus"].IsSequence() || n["imus"].size() == 0) throw Error("board.imus: expected a list", file, lineOf(n["imus"]));
    std::set<int> ids;
    for (const auto& m : n["imus"]) {
      checkKeys(m, {"id", "model", "position_m", "R_board_sensor", "timing_offset_s"}, "board.imus entry", file);
      SimulatedImu imu;
      imu.id = static_cast<int>(io::yamlDouble(m, "id", file));
      if (imu.id < 0 || !ids.insert(imu.id).second) throw Error("board.imus: ids must be distinct and >= 0", file, lineOf(m));
      try {
        imu.spec = imuPreset(m["model"] ? m["model"].as<std::string>() : "MPU6050");
      } catch (const Error& e) {
        throw Error(e.message(), file, lineOf(m["model"]));
      }
      imu.position_m = io::yamlVector3(m, "position_m", file);
      if (m["R_board_sensor"]) imu.R_board_sensor = io::yamlMatrix3(m, "R_board_sensor", file);
      const Eigen::Matrix3d& R = imu.R_board_sensor;
      if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 || std::abs(R.determinant() - 1.0) > 1e-6)
        throw Error("board.imus: R_board_sensor is not a rotation", file, lineOf(m["R_board_sensor"]));
      if (m["timing_offset_s"]) {
        imu.timing_offset_s = io::yamlDouble(m, "timing_offset_s", file);
        if (*imu.timing_offset_s < 0.0 || *imu.timing_offset_s >= 1.0 / board.rate_hz)
          throw Error("board.imus: timing_offset_s must be in [0, one sample interval)", file, lineOf(m));
      }
      board.imus.push_back(imu);
    }
  } else {
    // Square/circular layout: `count` IMUs on a circle through the corners of a square of side
    // `side_m` (count 4 gives the draft's board: corners of a 10 mm square), axes parallel.
    const YAML::Node l = n["layout"] ? n["layout"] : YAML::Node(YAML::NodeType::Map);
    if (n["layout"]) checkKeys(l, {"count", "side_m", "model"}, "board.layout", file);
    const int count = static_cast<int>(optDouble(l, "count", 4, file));
    if (count < 1 || count > 64) throw Error("board.layout.count must be 1..64", file, lineOf(l));
    const double side = optDouble(l, "side_m", 0.010, file);
    ImuModelSpec spec;
    try {
      spec = imuPreset(l["model"] ? l["model"].as<std::string>() : "MPU6050");
    } catch (const Error& e) {
      throw Error(e.message(), file, lineOf(l["model"]));
    }
    const double radius = count == 1 ? 0.0 : side / std::sqrt(2.0);
    for (int i = 0; i < count; ++i) {
      SimulatedImu imu;
      imu.id = i;
      imu.spec = spec;
      const double angle = constants::kPi / 4.0 + 2.0 * constants::kPi * i / count;
      imu.position_m = Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0.0);
      board.imus.push_back(imu);
    }
  }
  if (n["faults"]) parseFaults(n["faults"], board, duration_s, file);
}

void parseGnss(const YAML::Node& n, GnssSpec& g, bool& enabled, const std::string& file) {
  checkKeys(n, {"enabled", "rate_hz", "constellation", "nav_file", "systems", "signals", "elevation_mask_deg", "code_sigma_m",
                "phase_sigma_m", "doppler_sigma_hz", "multipath", "iono_residual_per_km", "tropo_residual_m",
                "tropo_wet_sigma_m", "tropo_wet_walk_m_per_sqrt_h", "receiver_clock_drift", "rover_pco_enu_m", "base_pco_enu_m"},
            "gnss", file);
  enabled = optBool(n, "enabled", true, file);
  g.rate_hz = optDouble(n, "rate_hz", g.rate_hz, file);
  if (!(g.rate_hz > 0.0 && g.rate_hz <= 100.0)) throw Error("gnss.rate_hz must be in (0, 100]", file, lineOf(n));
  const double ticks = 1e6 / g.rate_hz;
  if (std::abs(ticks - std::round(ticks)) > 1e-9)
    throw Error("gnss.rate_hz must divide one second into whole microseconds", file, lineOf(n["rate_hz"]));
  const std::string constellation = n["constellation"] ? n["constellation"].as<std::string>() : "nominal";
  if (n["nav_file"]) {
    g.nav_file = io::resolveRelativeTo(file, io::yamlString(n, "nav_file", file));
  } else if (constellation != "nominal") {
    throw Error("gnss.constellation: expected 'nominal' (or give nav_file)", file, lineOf(n["constellation"]));
  }
  if (n["systems"]) {
    g.systems.clear();
    for (const auto& s : n["systems"]) {
      const std::string v = s.as<std::string>();
      if (v != "G" && v != "E" && v != "C") throw Error("gnss.systems: expected G, E or C, got '" + v + "'", file, lineOf(s));
      g.systems.push_back(v[0]);
    }
  }
  if (n["signals"]) {
    if (!n["signals"].IsMap()) throw Error("gnss.signals: expected a mapping system -> [carrier codes]", file, lineOf(n["signals"]));
    for (const auto& kv : n["signals"]) {
      const std::string sys = kv.first.as<std::string>();
      if (sys.size() != 1) throw Error("gnss.signals: bad system '" + sys + "'", file, lineOf(kv.first));
      std::vector<std::string> codes;
      for (const auto& c : kv.second) {
        const std::string code = c.as<std::string>();
        if (code.size() != 3 || code[0] != 'L') throw Error("gnss.signals: expected carrier codes like L1C, got '" + code + "'", file, lineOf(c));
        codes.push_back(code);
      }
      if (codes.empty() || codes.size() > 3) throw Error("gnss.signals: one to three carriers per system", file, lineOf(kv.second));
      g.bands[sys[0]] = codes;
    }
  }
  g.elevation_mask_rad = optDouble(n, "elevation_mask_deg", g.elevation_mask_rad / kDegToRad, file) * kDegToRad;
  g.code_sigma_m = optDouble(n, "code_sigma_m", g.code_sigma_m, file);
  g.phase_sigma_m = optDouble(n, "phase_sigma_m", g.phase_sigma_m, file);
  g.doppler_sigma_hz = optDouble(n, "doppler_sigma_hz", g.doppler_sigma_hz, file);
  if (n["multipath"]) {
    const YAML::Node m = n["multipath"];
    checkKeys(m, {"code_m", "phase_m", "tau_s", "bursts_per_min", "burst_s", "burst_phase_m", "burst_code_m"}, "gnss.multipath", file);
    g.multipath_bursts_per_min = optDouble(m, "bursts_per_min", g.multipath_bursts_per_min, file);
    g.multipath_burst_s = optDouble(m, "burst_s", g.multipath_burst_s, file);
    g.multipath_burst_phase_m = optDouble(m, "burst_phase_m", g.multipath_burst_phase_m, file);
    g.multipath_burst_code_m = optDouble(m, "burst_code_m", g.multipath_burst_code_m, file);
    for (double v : {g.multipath_bursts_per_min, g.multipath_burst_s, g.multipath_burst_phase_m, g.multipath_burst_code_m})
      if (v < 0.0) throw Error("gnss.multipath: burst rate, length and sizes must be >= 0", file, lineOf(m));
    g.multipath_code_m = optDouble(m, "code_m", g.multipath_code_m, file);
    g.multipath_phase_m = optDouble(m, "phase_m", g.multipath_phase_m, file);
    g.multipath_tau_s = optDouble(m, "tau_s", g.multipath_tau_s, file);
    if (!(g.multipath_tau_s > 0.0)) throw Error("gnss.multipath.tau_s must be > 0", file, lineOf(m));
  }
  g.iono_residual_per_km = optDouble(n, "iono_residual_per_km", g.iono_residual_per_km, file);
  g.tropo_residual_m = optDouble(n, "tropo_residual_m", g.tropo_residual_m, file);
  g.tropo_wet_sigma_m = optDouble(n, "tropo_wet_sigma_m", g.tropo_wet_sigma_m, file);
  g.tropo_wet_walk_m_per_sqrt_h = optDouble(n, "tropo_wet_walk_m_per_sqrt_h", g.tropo_wet_walk_m_per_sqrt_h, file);
  g.receiver_clock_drift = optDouble(n, "receiver_clock_drift", g.receiver_clock_drift, file);
  if (n["rover_pco_enu_m"]) g.rover_pco_enu_m = io::yamlVector3(n, "rover_pco_enu_m", file);
  if (n["base_pco_enu_m"]) g.base_pco_enu_m = io::yamlVector3(n, "base_pco_enu_m", file);
  for (double v : {g.code_sigma_m, g.phase_sigma_m, g.doppler_sigma_hz, g.multipath_code_m, g.multipath_phase_m,
                   g.iono_residual_per_km, g.tropo_residual_m, g.tropo_wet_sigma_m, g.tropo_wet_walk_m_per_sqrt_h})
    if (v < 0.0) throw Error("gnss: noise and residual levels must be >= 0", file, lineOf(n));
}

void parseOutages(const YAML::Node& n, std::vector<OutageSpec>& out, const std::string& file) {
  if (!n.IsSequence()) throw Error("outages: expected a list", file, lineOf(n));
  for (const auto& o : n) {
    checkKeys(o, {"start_s", "duration_s", "below_elevation_deg", "azimuth_deg", "label"}, "outage", file);
    OutageSpec s;
    s.start_s = io::yamlDouble(o, "start_s", file);
    s.duration_s = io::yamlDouble(o, "duration_s", file);
    if (s.start_s < 0.0 || !(s.duration_s > 0.0)) throw Error("outage: need start_s >= 0 and duration_s > 0", file, lineOf(o));
    s.label = o["label"] ? o["label"].as<std::string>() : "outage";
    if (o["below_elevation_deg"] || o["azimuth_deg"]) {
      s.all = false;
      s.below_elevation_rad = io::yamlDouble(o, "below_elevation_deg", file) * kDegToRad;
      const YAML::Node az = o["azimuth_deg"];
      if (!az || !az.IsSequence() || az.size() != 2)
        throw Error("outage: azimuth_deg must be [from, to] (clockwise)", file, lineOf(o));
      s.azimuth_from_rad = std::fmod(az[0].as<double>() + 720.0, 360.0) * kDegToRad;
      s.azimuth_to_rad = std::fmod(az[1].as<double>() + 720.0, 360.0) * kDegToRad;
    }
    out.push_back(s);
  }
}

void parseSlips(const YAML::Node& n, Scenario& sc, const std::string& file) {
  checkKeys(n, {"listed", "random"}, "slips", file);
  if (n["listed"]) {
    for (const auto& s : n["listed"]) {
      checkKeys(s, {"time_s", "sat", "signal", "cycles", "lli"}, "slips.listed entry", file);
      ListedSlip l;
      l.time_s = io::yamlDouble(s, "time_s", file);
      l.sat = io::yamlString(s, "sat", file);
      l.signal = io::yamlString(s, "signal", file);
      const double cycles = io::yamlDouble(s, "cycles", file);
      if (cycles != std::round(cycles) || cycles == 0.0) throw Error("slips: cycles must be a non-zero integer", file, lineOf(s));
      l.cycles = static_cast<long>(cycles);
      l.lli = optBool(s, "lli", false, file);
      if (l.signal.size() != 3 || l.signal[0] != 'L') throw Error("slips: signal must be a carrier code like L1C", file, lineOf(s));
      sc.listed_slips.push_back(l);
    }
  }
  if (n["random"]) {
    const YAML::Node r = n["random"];
    checkKeys(r, {"count", "start_s", "end_s", "max_cycles", "lli_probability", "both_bands_probability"}, "slips.random", file);
    RandomSlips& s = sc.random_slips;
    s.count = static_cast<int>(optDouble(r, "count", 0, file));
    s.start_s = optDouble(r, "start_s", 0.0, file);
    s.end_s = optDouble(r, "end_s", 0.0, file);
    s.max_cycles = static_cast<int>(optDouble(r, "max_cycles", s.max_cycles, file));
    s.lli_probability = optDouble(r, "lli_probability", s.lli_probability, file);
    s.both_bands_probability = optDouble(r, "both_bands_probability", s.both_bands_probability, file);
    if (s.count < 0 || s.max_cycles < 1 || s.lli_probability < 0 || s.lli_probability > 1 ||
        s.both_bands_probability < 0 || s.both_bands_probability > 1)
      throw Error("slips.random: count >= 0, max_cycles >= 1, probabilities in [0, 1]", file, lineOf(r));
  }
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error("YAML syntax error: " + e.msg, file, e.mark.line + 1);
  }
  if (!root.IsMap()) throw Error("a scenario must be a YAML mapping", file);
  checkKeys(root, {"seed", "start_time", "start_gpst", "duration_s", "base_llh_deg", "base_ecef_m", "rover_start_enu_m",
                   "initial_heading_deg", "truth_rate_hz", "trajectory", "vibration", "board", "gnss", "outages", "slips"},
            "scenario", file);
  Scenario sc;
  sc.path = file;
  sc.text = text;
  const double seed = optDouble(root, "seed", 1, file);
  if (seed < 0 || seed != std::floor(seed)) throw Error("seed: expected a non-negative integer", file, lineOf(root["seed"]));
  sc.seed = static_cast<std::uint64_t>(seed);
  sc.start = parseStartTime(root, file);
  sc.duration_s = io::yamlDouble(root, "duration_s", file);
  if (!(sc.duration_s > 0.0 && sc.duration_s <= 86400.0)) throw Error("duration_s must be in (0, 86400]", file, lineOf(root["duration_s"]));
  if (root["base_ecef_m"]) {
    sc.base_ecef = io::yamlVector3(root, "base_ecef_m", file);
  } else {
    const Eigen::Vector3d llh = io::yamlVector3(root, "base_llh_deg", file);
    if (std::abs(llh.x()) > 90.0) throw Error("base_llh_deg: latitude out of range", file, lineOf(root["base_llh_deg"]));
    sc.base_ecef = geodeticToEcef({llh.x() * kDegToRad, llh.y() * kDegToRad, llh.z()});
  }
  if (sc.base_ecef.norm() < 6.0e6 || sc.base_ecef.norm() > 6.5e6)
    throw Error("base position is not near the Earth's surface", file);
  if (root["rover_start_enu_m"]) sc.rover_start_enu_m = io::yamlVector3(root, "rover_start_enu_m", file);
  sc.initial_heading_rad = optDouble(root, "initial_heading_deg", 0.0, file) * kDegToRad;
  sc.truth_rate_hz = optDouble(root, "truth_rate_hz", sc.truth_rate_hz, file);
  if (!(sc.truth_rate_hz > 0.0 && sc.truth_rate_hz <= 1000.0)) throw Error("truth_rate_hz must be in (0, 1000]", file, lineOf(root));

  if (root["trajectory"]) {
    if (!root["trajectory"].IsSequence()) throw Error("trajectory: expected a list of segments", file, lineOf(root["trajectory"]));
    double speed = 0.0, yawRate = 0.0;
    for (const auto& n : root["trajectory"]) sc.segments.push_back(parseSegment(n, speed, yawRate, sc.segments, file));
  }
  if (root["vibration"]) {
    const YAML::Node v = root["vibration"];
    checkKeys(v, {"attitude_amplitude_deg", "vertical_amplitude_m", "frequencies_hz", "full_amplitude_speed_mps"}, "vibration",
              file);
    if (v["attitude_amplitude_deg"]) sc.vibration.attitude_amplitude_rad = io::yamlVector3(v, "attitude_amplitude_deg", file) * kDegToRad;
    sc.vibration.vertical_amplitude_m = optDouble(v, "vertical_amplitude_m", 0.0, file);
    sc.vibration.full_amplitude_speed_mps =
        optDouble(v, "full_amplitude_speed_mps", sc.vibration.full_amplitude_speed_mps, file);
    if (!(sc.vibration.full_amplitude_speed_mps > 0.0))
      throw Error("vibration.full_amplitude_speed_mps must be > 0", file, lineOf(v["full_amplitude_speed_mps"]));
    if (v["frequencies_hz"]) {
      for (const auto& f : v["frequencies_hz"]) {
        const double hz = f.as<double>();
        if (!(hz > 0.0 && hz < 20.0)) throw Error("vibration.frequencies_hz: each in (0, 20) Hz", file, lineOf(f));
        sc.vibration.frequencies_hz.push_back(hz);
      }
    }
    if (sc.vibration.frequencies_hz.empty() &&
        (sc.vibration.attitude_amplitude_rad.norm() > 0.0 || sc.vibration.vertical_amplitude_m > 0.0))
      throw Error("vibration: amplitudes need frequencies_hz", file, lineOf(v));
  }
  parseBoard(root["board"] ? root["board"] : YAML::Node(YAML::NodeType::Map), sc.board, sc.duration_s, file);
  if (root["gnss"]) parseGnss(root["gnss"], sc.gnss, sc.simulate_gnss, file);
  for (char sys : sc.gnss.systems) {
    if (sc.gnss.bands.count(sys)) continue;
    if (sys == 'G') sc.gnss.bands[sys] = {"L1C", "L2W"};
    if (sys == 'E') sc.gnss.bands[sys] = {"L1C", "L5Q"};
    if (sys == 'C') sc.gnss.bands[sys] = {"L2I", "L6I"};
  }
  for (const auto& [sys, carriers] : sc.gnss.bands)
    for (const auto& c : carriers)
      if (gnss::carrierFrequency(static_cast<gnss::GnssSystem>(sys), c) <= 0.0)
        throw Error(std::string("gnss.signals: ") + sys + " has no carrier " + c, file, lineOf(root["gnss"]));
  if (root["outages"]) parseOutages(root["outages"], sc.outages, file);
  if (root["slips"]) parseSlips(root["slips"], sc, file);
  if (sc.random_slips.end_s <= 0.0) sc.random_slips.end_s = sc.duration_s;
  return sc;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open scenario", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

}  // namespace slipguard::sim
