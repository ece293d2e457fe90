#include "slipguard/io/campaign_manifest.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/solve_config.h"
#include "slipguard/io/yaml.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>

namespace slipguard::io {
namespace {

long lineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// Solve keys whose values are file names (one, or a list for rover, base, nav).
bool isPathKey(const std::string& key) {
  static const std::set<std::string> keys{"rover", "base", "nav", "antex", "imu", "cluster", "imu_noise"};
  return keys.count(key) > 0;
}

std::string absolute(const std::string& file, const std::string& relative) {
  return std::filesystem::absolute(resolveRelativeTo(file, relative)).lexically_normal().string();
}

// A solve key's value with its file names made absolute against `file`.
YAML::Node resolvedValue(const std::string& key, const YAML::Node& value, const std::string& file) {
  if (!isPathKey(key)) return YAML::Clone(value);
  if (value.IsScalar()) return YAML::Node(absolute(file, value.Scalar()));
  if (!value.IsSequence()) throw Error("'" + key + "': expected a file or a list of files", file, lineOf(value));
  YAML::Node list(YAML::NodeType::Sequence);
  for (const auto& item : value) {
    if (!item.IsScalar()) throw Error("'" + key + "': expected a file name in the list", file, lineOf(item));
    list.push_back(absolute(file, item.Scalar()));
  }
  return list;
}

// A value as one line of YAML (flow style). Kept as text: a YAML::Node's assignment writes
// through to the node it shares, so nodes must not sit in a container that moves them.
std::string flowText(const YAML::Node& value) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Flow << value;
  return e.c_str();
}

using SolveKeys = std::vector<std::pair<std::string, std::string>>;  // key, flow YAML text; in order

// Copies the solve keys of `from` (written in `file`) over `into`; output_dir dropped.
void mergeSolveKeys(SolveKeys& into, const YAML::Node& from,
                    const std::string& file, const std::set<std::string>& campaignKeys) {
  for (const auto& kv : from) {
    const std::string key = kv.first.as<std::string>();
    if (campaignKeys.count(key)) continue;
    if (!isSolveConfigKey(key)) throw Error("unknown key '" + key + "' (not a solve configuration key)", file, lineOf(kv.first));
    if (key == "output_dir") continue;
    const std::string value = flowText(resolvedValue(key, kv.second, file));
    bool replaced = false;
    for (auto& [k, v] : into)
      if (k == key) v = value, replaced = true;
    if (!replaced) into.emplace_back(key, value);
  }
  // The three ways to give the base position exclude each other: the stronger source's wins.
  static const std::set<std::string> basePosition{"base_position", "base_position_ecef", "base_position_llh"};
  std::string strongest;
  for (const auto& kv : from)
    if (basePosition.count(kv.first.as<std::string>())) strongest = kv.first.as<std::string>();
  if (strongest.empty()) return;
  for (auto it = into.begin(); it != into.end();)
    it = basePosition.count(it->first) && it->first != strongest ? into.erase(it) : it + 1;
}

void checkName(const std::string& name, const YAML::Node& node, const std::string& path) {
  const bool ok = !name.empty() && name[0] != '.' &&
                  name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                      std::string::npos;
  if (!ok)
    throw Error("session name '" + name + "': use letters, digits, '_', '-' and '.' (it names the session's folder)",
                path, lineOf(node));
}

SlurmOptions readSlurm(const YAML::Node& node, const std::string& path) {
  SlurmOptions s;
  if (!node) return s;
  if (!node.IsMap()) throw Error("'slurm': expected a map (partition, time, mem_per_task, cpus_per_task)", path, lineOf(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key == "partition") s.partition = yamlString(node, key, path);
    else if (key == "time") s.time = yamlString(node, key, path);
    else if (key == "mem_per_task") s.memPerTask = yamlString(node, key, path);
    else if (key == "cpus_per_task") {
      s.cpusPerTask = static_cast<int>(yamlDouble(node, key, path));
      if (s.cpusPerTask < 1) throw Error("'slurm.cpus_per_task': must be at least 1", path, lineOf(kv.second));
    } else {
      throw Error("'slurm': unknown key '" + key + "' (partition, time, mem_per_task, cpus_per_task)", path,
                  lineOf(kv.first));
    }
  }
  return s;
}

std::string emit(const SolveKeys& keys) {
  std::string text;
  for (const auto& [k, v] : keys) text += k + ": " + v + "\n";
  return text;
}

}  // namespace

CampaignManifest readCampaignManifest(const std::string& path) {
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) throw Error("expected a YAML map with 'sessions' (and optionally 'defaults', 'slurm')", path);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "defaults" && key != "sessions" && key != "slurm")
      throw Error("unknown key '" + key + "' (defaults, sessions, slurm)", path, lineOf(kv.first));
  }
  CampaignManifest m;
  m.path = path;
  m.slurm = readSlurm(root["slurm"], path);
  const std::set<std::string> campaignKeys{"name", "config", "truth", "truth_llh", "truth_ecef"};
  SolveKeys defaults;
  if (const YAML::Node d = root["defaults"]) {
    if (!d.IsMap()) throw Error("'defaults': expected a map of solve configuration keys", path, lineOf(d));
    mergeSolveKeys(defaults, d, path, {});
  }
  const YAML::Node sessions = root["sessions"];
  if (!sessions || !sessions.IsSequence() || sessions.size() == 0)
    throw Error("'sessions': expected a non-empty list of sessions ({name: ..., config: ...} or {name: ..., rover: ...})", path,
                sessions ? lineOf(sessions) : 0);
  std::map<std::string, long> seen;
  for (const YAML::Node& s : sessions) {
    if (!s.IsMap() || !s["name"]) throw Error("a session needs a 'name'", path, lineOf(s));
    CampaignSession session;
    session.name = yamlString(s, "name", path);
    checkName(session.name, s["name"], path);
    if (seen.count(session.name))
      throw Error("session name '" + session.name + "' given twice (also on line " + std::to_string(seen[session.name]) + ")",
                  path, lineOf(s["name"]));
    seen[session.name] = lineOf(s["name"]);
    if (!s["config"] && !s["rover"])
      throw Error("session '" + session.name + "': give a solve configuration (config: FILE) or its inputs (rover:, base:, nav:, ...)",
                  path, lineOf(s));
    auto keys = defaults;
    if (s["config"]) {
      const std::string config = absolute(path, yamlString(s, "config", path));
      const YAML::Node c = loadYamlFile(config);
      if (!c.IsMap()) throw Error("expected a YAML map of solve keys (session '" + session.name + "')", config);
      mergeSolveKeys(keys, c, config, {});
    }
    mergeSolveKeys(keys, s, path, campaignKeys);
    session.solveConfig = emit(keys);

    const int truths = (s["truth"] ? 1 : 0) + (s["truth_llh"] ? 1 : 0) + (s["truth_ecef"] ? 1 : 0);
    if (truths > 1) throw Error("session '" + session.name + "': give one of truth, truth_llh and truth_ecef", path, lineOf(s));
    if (s["truth"]) session.truthCsv = absolute(path, yamlString(s, "truth", path));
    if (s["truth_ecef"]) session.truthEcef = yamlVector3(s, "truth_ecef", path);
    if (s["truth_llh"]) {
      const Eigen::Vector3d llh = yamlVector3(s, "truth_llh", path);
      session.truthEcef = geodeticToEcef({llh[0] * constants::kDegToRad, llh[1] * constants::kDegToRad, llh[2]});
    }
    m.sessions.push_back(std::move(session));
  }
  return m;
}

}  // namespace slipguard::io
