#include "slipguard/io/campaign_plan.h"

#include "slipguard/core/error.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>

namespace slipguard::io {
namespace {

namespace fs = std::filesystem;

std::string planFile(const std::string& dir) { return campaignStateDir(dir) + "/plan.yaml"; }

void writeText(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

// The bytes of a session's input files (the solve keys that name files; missing ones count 0).
std::uintmax_t inputBytesOf(const std::string& solveConfig) {
  const YAML::Node c = YAML::Load(solveConfig);
  std::uintmax_t bytes = 0;
  auto add = [&bytes](const std::string& path) {
    std::error_code ec;
    const std::uintmax_t n = fs::file_size(path, ec);
    if (!ec) bytes += n;
  };
  for (const char* key : {"rover", "base", "nav", "imu"}) {
    const YAML::Node n = c[key];
    if (n && n.IsScalar()) add(n.Scalar());
    if (n && n.IsSequence())
      for (const auto& item : n) add(item.Scalar());
  }
  return bytes;
}

}  // namespace

std::vector<std::size_t> largestFirst(const std::vector<CampaignTask>& tasks, std::vector<std::size_t> indices) {
  std::stable_sort(indices.begin(), indices.end(),
                   [&tasks](std::size_t a, std::size_t b) { return tasks[a].inputBytes > tasks[b].inputBytes; });
  return indices;
}

std::string fingerprintOf(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64 offset basis
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string campaignStateDir(const std::string& dir) { return dir + "/.campaign"; }
std::string taskWorkDir(const CampaignPlan& p, const CampaignTask& t) { return campaignStateDir(p.dir) + "/work/" + t.id; }
std::string taskLogFile(const CampaignPlan& p, const CampaignTask& t) { return campaignStateDir(p.dir) + "/logs/" + t.id + ".log"; }
std::string taskMarker(const CampaignPlan& p, const CampaignTask& t, const std::string& kind) {
  return campaignStateDir(p.dir) + "/state/" + t.id + "." + kind;
}
std::string taskOutputDir(const CampaignPlan& p, const CampaignTask& t) { return p.dir + "/" + t.output; }
std::string campaignSlurmDir(const CampaignPlan& p) { return campaignStateDir(p.dir) + "/slurm"; }

CampaignPlan writeCampaignPlan(const CampaignManifest& manifest, const std::string& dir) {
  CampaignPlan plan;
  plan.dir = fs::absolute(dir).lexically_normal().string();
  if (!plan.dir.empty() && plan.dir.back() == '/') plan.dir.pop_back();
  plan.manifest = fs::absolute(manifest.path).lexically_normal().string();
  plan.slurm = manifest.slurm;
  const std::string state = campaignStateDir(plan.dir);
  for (const char* sub : {"configs", "work", "logs", "state", "slurm"}) ensureDirectory(state + "/" + sub);

  for (const CampaignSession& s : manifest.sessions) {
    const std::string config = state + "/configs/" + s.name + ".yaml";
    // Rewritten only when it changed, so a re-plan leaves the files of finished work alone.
    std::string old;
    if (fs::exists(config)) {
      std::FILE* f = std::fopen(config.c_str(), "rb");
      char buf[4096];
      std::size_t n;
      while (f && (n = std::fread(buf, 1, sizeof buf, f)) > 0) old.append(buf, n);
      if (f) std::fclose(f);
    }
    if (old != s.solveConfig) writeText(config, s.solveConfig);
    CampaignSession kept = s;
    kept.solveConfig = config;
    plan.sessions.push_back(kept);

    CampaignTask task;
    task.id = s.name;
    task.session = s.name;
    task.arguments = {"solve", config};
    task.output = s.name;
    std::string described;
    for (const std::string& a : task.arguments) described += a + "\n";
    task.fingerprint = fingerprintOf(described + s.solveConfig);
    task.inputBytes = inputBytesOf(s.solveConfig);
    plan.tasks.push_back(task);
  }

  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "manifest" << YAML::Value << plan.manifest;
  out << YAML::Key << "slurm" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "partition" << YAML::Value << plan.slurm.partition << YAML::Key << "time" << YAML::Value
      << plan.slurm.time << YAML::Key << "mem_per_task" << YAML::Value << plan.slurm.memPerTask << YAML::Key
      << "cpus_per_task" << YAML::Value << plan.slurm.cpusPerTask << YAML::EndMap;
  out << YAML::Key << "sessions" << YAML::Value << YAML::BeginSeq;
  for (const CampaignSession& s : plan.sessions) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name << YAML::Key << "config" << YAML::Value
        << s.solveConfig << YAML::Key << "truth" << YAML::Value << s.truthCsv;
    if (s.truthEcef) {
      out << YAML::Key << "truth_ecef" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (int i = 0; i < 3; ++i) out << (*s.truthEcef)[i];
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "tasks" << YAML::Value << YAML::BeginSeq;
  for (const CampaignTask& t : plan.tasks) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << t.id << YAML::Key << "session" << YAML::Value
        << t.session << YAML::Key << "arguments" << YAML::Value << YAML::Flow << t.arguments << YAML::Key << "output"
        << YAML::Value << t.output << YAML::Key << "fingerprint" << YAML::Value << t.fingerprint << YAML::Key
        << "input_bytes" << YAML::Value << t.inputBytes << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  writeText(planFile(plan.dir), std::string(out.c_str()) + "\n");
  return plan;
}

CampaignPlan readCampaignPlan(const std::string& dir) {
  CampaignPlan plan;
  plan.dir = fs::absolute(dir).lexically_normal().string();
  if (!plan.dir.empty() && plan.dir.back() == '/') plan.dir.pop_back();
  const std::string path = planFile(plan.dir);
  if (!fs::exists(path))
    throw Error("not a campaign folder (no .campaign/plan.yaml; made by slipguard campaign MANIFEST -o DIR)", dir);
  const YAML::Node root = loadYamlFile(path);
  try {
    plan.manifest = root["manifest"].as<std::string>();
    const YAML::Node s = root["slurm"];
    plan.slurm.partition = s["partition"].as<std::string>();
    plan.slurm.time = s["time"].as<std::string>();
    plan.slurm.memPerTask = s["mem_per_task"].as<std::string>();
    plan.slurm.cpusPerTask = s["cpus_per_task"].as<int>();
    for (const YAML::Node& n : root["sessions"]) {
      CampaignSession session;
      session.name = n["name"].as<std::string>();
      session.solveConfig = n["config"].as<std::string>();
      session.truthCsv = n["truth"].as<std::string>();
      if (n["truth_ecef"]) session.truthEcef = yamlVector3(n, "truth_ecef", path);
      plan.sessions.push_back(session);
    }
    for (const YAML::Node& n : root["tasks"]) {
      CampaignTask t;
      t.id = n["id"].as<std::string>();
      t.session = n["session"].as<std::string>();
      t.arguments = n["arguments"].as<std::vector<std::string>>();
      t.output = n["output"].as<std::string>();
      t.fingerprint = n["fingerprint"].as<std::string>();
      t.inputBytes = n["input_bytes"].as<std::uintmax_t>();
      plan.tasks.push_back(t);
    }
  } catch (const YAML::Exception& e) {
    throw Error(std::string("damaged campaign plan: ") + e.what(), path);
  }
  return plan;
}

}  // namespace slipguard::io
