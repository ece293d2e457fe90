#pragma once
// The manifest of `slipguard campaign` (README "Campaigns"): many sessions, each a solve
// configuration, plus what a campaign needs beyond solve (truth to score against, Slurm options).
//
//   defaults: {elevation_mask_deg: 15}         # solve keys applied to every session
//   slurm: {partition: batch, time: "00:30:00", mem_per_task: 2G, cpus_per_task: 1}
//   sessions:
//     - {name: nagoya, config: nagoya.yaml, truth_llh: [35.13, 136.97, 104.8]}
//     - {name: day2, rover: r2.obs, base: b2.obs, nav: [n2.nav], base_position_ecef: [x, y, z],
//        truth: truth.csv}
//
// A session's solve keys are, from weakest to strongest: the defaults, its `config:` file, its
// own keys. Paths are relative to the file they are written in (the manifest or the config);
// output_dir is dropped (the campaign puts each session in DIR/NAME).
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

struct CampaignSession {
  std::string name;           // a file name: letters, digits, '_', '-', '.'; not starting with '.'
  std::string solveConfig;    // the session's solve configuration as YAML text, absolute paths
  std::string truthCsv;       // truth.csv to score against (absolute); empty: none
  std::optional<Eigen::Vector3d> truthEcef;  // a static truth point (truth_llh / truth_ecef)
};

/// Slurm options per task (sbatch's --partition, --time, --mem, --cpus-per-task); empty or 0:
/// not passed, the cluster's default.
struct SlurmOptions {
  std::string partition, time, memPerTask;
  int cpusPerTask = 0;
};

struct CampaignManifest {
  std::string path;
  std::vector<CampaignSession> sessions;
  SlurmOptions slurm;
};

/// Reads a manifest; throws slipguard::Error naming the file and line for a missing or
/// duplicated name, an unknown key (solve keys are checked against readSolveConfig's), a
/// session with neither `config:` nor `rover:`, or an unreadable `config:` file. Input files
/// are not opened here: a missing or bad one fails that session's task, not the campaign.
CampaignManifest readCampaignManifest(const std::string& path);

}  // namespace slipguard::io
