#pragma once
// solve_bench's inputs: the data sets and solve variants it runs, the slipguard and rnx2rtkp
// configurations it writes for them, and the fix rate of a .pos file.
#include "bench_process.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace slipguard::bench {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Configurations

/// One way of solving a data set's files: GNSS-only, or with the IMU log fused (all IMUs of the
/// cluster, or those of imu_select).
struct Variant {
  std::string suffix;  // appended to the data set's name in the table ("" = GNSS-only)
  fs::path imu, cluster;
  std::vector<int> imuSelect;  // empty: every IMU of the cluster
};

struct Dataset {
  std::string name;
  fs::path rover, base;
  std::vector<fs::path> nav;
  std::string systems;                 // letters, e.g. "GECJ"
  std::optional<std::string> baseLlh;  // "lat lon h" (deg, deg, m ellipsoidal); none: base header
  int frequencies = 2;
  std::vector<Variant> variants{Variant{}};  // each solved beside the same RTKLIB runs
};

/// ../shared/data/nagoya_static (G+E+C+J, the surveyed base) and sim_drive_a (G+E+C, GNSS-only;
/// rnx2rtkp: pos1-navsys = 1 + 8 + 32 = 41, data/rtklib_rtk.conf's 13 has no BeiDou).
inline Dataset nagoyaDataset(const std::string& data) {
  Dataset n;
  n.name = "nagoya_static";
  const fs::path d = fs::path(data) / n.name;
  n.rover = d / "rover.obs";
  n.base = d / "base.obs";
  n.nav = {d / "base.nav"};
  n.systems = "GECJ";
  n.baseLlh = "35.134707705 136.977577939 104.853";
  return n;
}

inline Dataset simDriveDataset(const std::string& data) {
  Dataset s;
  s.name = "sim_drive_a";
  const fs::path e = fs::path(data) / s.name;
  s.rover = e / "rover.obs";
  s.base = e / "base.obs";
  s.nav = {e / "brdc.nav"};
  s.systems = "GEC";
  return s;
}

/// data/sim_drive.yaml stretched to `minutes`: the trajectory, the outages, the listed slips and
/// the random-slip window are repeated every `base` seconds (the drive's length, 300 s); the rest
/// is kept, except the IMU board (1 IMU at 10 Hz instead of 4 at 100 Hz): the solve is GNSS-only,
/// and the 100 Hz cluster would make the 60 min simulation take most of the time budget.
inline std::string stretchedScenario(const fs::path& source, int minutes) {
  YAML::Node root = YAML::LoadFile(source.string());
  const double target = 60.0 * minutes;
  double base = 0;
  for (const auto& seg : root["trajectory"]) base += seg["duration_s"].as<double>();
  if (!(base > 0)) throw std::runtime_error("no trajectory in " + source.string());
  const int reps = std::max(1, static_cast<int>(target / base));
  const double rest = target - reps * base;

  YAML::Node trajectory(YAML::NodeType::Sequence);
  for (int r = 0; r < reps; ++r)
    for (const auto& seg : root["trajectory"]) trajectory.push_back(YAML::Clone(seg));
  if (rest > 1e-9) {
    YAML::Node s;
    s["type"] = "static";
    s["duration_s"] = rest;
    trajectory.push_back(s);
  }
  root["trajectory"] = trajectory;
  root["duration_s"] = target;

  auto repeated = [&](const YAML::Node& list, const char* timeKey) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (int r = 0; r < reps; ++r)
      for (const auto& item : list) {
        YAML::Node n = YAML::Clone(item);
        n[timeKey] = item[timeKey].as<double>() + r * base;
        if (n["label"]) n["label"] = item["label"].as<std::string>() + "_" + std::to_string(r + 1);
        out.push_back(n);
      }
    return out;
  };
  if (root["outages"] && root["outages"].IsSequence()) root["outages"] = repeated(root["outages"], "start_s");
  if (YAML::Node slips = root["slips"]) {
    if (slips["listed"] && slips["listed"].IsSequence()) slips["listed"] = repeated(slips["listed"], "time_s");
    if (YAML::Node random = slips["random"]) {
      if (random["count"]) random["count"] = random["count"].as<int>() * reps;
      if (random["end_s"]) random["end_s"] = random["end_s"].as<double>() + (reps - 1) * base;
    }
  }
  if (YAML::Node board = root["board"]) {
    board["rate_hz"] = 10;
    if (board["layout"]) board["layout"]["count"] = 1;
  }
  YAML::Emitter e;
  e << root;
  return std::string("# solve_bench: ") + source.string() + " stretched to " + std::to_string(minutes) +
         " min (segments repeated " + std::to_string(reps) + "x)\n" + e.c_str() + "\n";
}

/// Where a bench runs: the slipguard binary (SLIPGUARD_BIN, else the build's), the shared data
/// (SLIPGUARD_SHARED_DATA, else the configured folder), the work folder (created; `work`, else
/// a temporary one named after the bench) and whether rnx2rtkp is on the PATH.
struct BenchEnvironment {
  std::string slipguard, data;
  fs::path work;
  bool haveRtklib = false;
};

/// nullopt (after a message) when the binary is missing.
inline std::optional<BenchEnvironment> benchEnvironment(const std::string& bench, const std::string& binary,
                                                        const std::string& dataDir, const fs::path& work) {
  BenchEnvironment e;
  e.data = dataDir;
  if (const char* env = std::getenv("SLIPGUARD_SHARED_DATA")) e.data = env;
  e.slipguard = binary;
  if (const char* env = std::getenv("SLIPGUARD_BIN")) e.slipguard = env;
  if (!fs::exists(e.slipguard)) {
    std::fprintf(stderr, "%s: slipguard binary not found at %s (build the 'slipguard' target or set SLIPGUARD_BIN)\n",
                 bench.c_str(), e.slipguard.c_str());
    return std::nullopt;
  }
  e.work = work.empty() ? fs::temp_directory_path() / ("slipguard_" + bench) : work;
  fs::create_directories(e.work);
  e.haveRtklib = std::system("command -v rnx2rtkp >/dev/null 2>&1") == 0;
  std::printf("%s: slipguard %s\n  work folder %s, shared data %s\n", bench.c_str(), e.slipguard.c_str(),
              e.work.string().c_str(), e.data.c_str());
  if (!e.haveRtklib) std::printf("  SKIP RTKLIB: rnx2rtkp not found in PATH (Debian package rtklib): no ratios\n");
  return e;
}

inline int rtklibNavsys(const std::string& systems) {
  int n = 0;
  for (char c : systems) n |= c == 'G' ? 1 : c == 'R' ? 4 : c == 'E' ? 8 : c == 'J' ? 16 : c == 'C' ? 32 : 0;
  return n;
}

inline void writeSolveConfig(const Dataset& d, const Variant& v, const fs::path& yaml, const fs::path& outDir) {
  std::ofstream f(yaml);
  f << "# written by solve_bench\n";
  f << "rover: " << d.rover.string() << "\nbase: " << d.base.string() << "\nnav: [";
  for (std::size_t i = 0; i < d.nav.size(); ++i) f << (i ? ", " : "") << d.nav[i].string();
  f << "]\n";
  if (!v.imu.empty()) {
    f << "imu: " << v.imu.string() << "\ncluster: " << v.cluster.string() << "\n";
    if (!v.imuSelect.empty()) {
      f << "imu_select: [";
      for (std::size_t i = 0; i < v.imuSelect.size(); ++i) f << (i ? ", " : "") << v.imuSelect[i];
      f << "]\n";
    }
  }
  if (d.baseLlh) {
    std::istringstream in(*d.baseLlh);
    std::string a, b, c;
    in >> a >> b >> c;
    f << "base_position_llh: [" << a << ", " << b << ", " << c << "]\n";
  } else {
    f << "base_position: header\n";
  }
  f << "systems: [";
  for (std::size_t i = 0; i < d.systems.size(); ++i) f << (i ? ", " : "") << d.systems[i];
  f << "]\nfrequencies: " << d.frequencies << "\nelevation_mask_deg: 15\noutput_dir: " << outDir.string() << "\n";
}

/// data/rtklib_rtk.conf with the keys of `overrides` replaced (a built-in copy if the file is absent).
inline void writeRtklibConfig(const fs::path& path, const std::map<std::string, std::string>& overrides) {
  std::string text = readText(fs::path(SLIPGUARD_SOURCE_DIR) / "data" / "rtklib_rtk.conf");
  if (text.empty())
    text = "pos1-posmode=kinematic\npos1-frequency=l1+2\npos1-soltype=forward\npos1-elmask=15\npos1-ionoopt=brdc\n"
           "pos1-tropopt=saas\npos1-sateph=brdc\npos1-navsys=41\npos2-armode=continuous\npos2-arthres=3\n"
           "out-solformat=llh\nant2-postype=rinexhead\n";
  std::ofstream f(path);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    std::string key = eq == std::string::npos ? "" : line.substr(0, eq);
    key.erase(std::remove_if(key.begin(), key.end(), [](unsigned char c) { return std::isspace(c); }), key.end());
    if (!key.empty() && key[0] != '#' && overrides.count(key)) continue;
    f << line << "\n";
  }
  f << "# solve_bench overrides\n";
  for (const auto& [k, v] : overrides) f << k << "=" << v << "\n";
}

inline std::map<std::string, std::string> rtklibOverrides(const Dataset& d, const std::string& soltype) {
  std::map<std::string, std::string> o{{"pos1-soltype", soltype},
                                       {"pos1-navsys", std::to_string(rtklibNavsys(d.systems))},
                                       {"pos1-frequency", d.frequencies == 1 ? "l1" : d.frequencies == 2 ? "l1+2" : "l1+2+3"},
                                       {"pos1-elmask", "15"}};
  if (d.baseLlh) {
    std::istringstream in(*d.baseLlh);
    std::string a, b, c;
    in >> a >> b >> c;
    o["ant2-postype"] = "llh";
    o["ant2-pos1"] = a;
    o["ant2-pos2"] = b;
    o["ant2-pos3"] = c;
  } else {
    o["ant2-postype"] = "rinexhead";
  }
  return o;
}

/// Fraction of Q=1 rows of an RTKLIB .pos file.
inline double posFixRate(const fs::path& pos) {
  std::ifstream in(pos);
  std::string line;
  std::size_t rows = 0, fixed = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream s(line);
    std::string date, time;
    int q = 0;
    double x, y, z;
    if (!(s >> date >> time >> x >> y >> z >> q)) continue;
    ++rows;
    fixed += q == 1;
  }
  return rows ? static_cast<double>(fixed) / rows : 0.0;
}


}  // namespace slipguard::bench
