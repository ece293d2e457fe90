#pragma once
// A campaign's plan: its task list and where everything lives in the campaign folder DIR.
// A task is one ordinary `slipguard` command line that writes one output folder; the plan
// knows nothing of what the command does (a session's solve today, a chunk of one later), so
// the runners, the markers and `campaign status` work the same for any task.
//
//   DIR/NAME/                          a session's outputs, there only once complete
//   DIR/campaign_summary.{csv,json,png}
//   DIR/.campaign/plan.yaml            the tasks (this file's CampaignPlan)
//   DIR/.campaign/configs/NAME.yaml    each session's solve configuration
//   DIR/.campaign/work/ID/             a task's outputs while it runs (renamed when complete)
//   DIR/.campaign/logs/ID.log          a task's stdout and stderr
//   DIR/.campaign/state/ID.{running,done,failed}
//   DIR/.campaign/slurm/               the array job script, its logs, jobs.txt (ids submitted)
#include "slipguard/io/campaign_manifest.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace slipguard::io {

struct CampaignTask {
  std::string id;                      // unique in the plan; a file name
  std::string session;                 // the session it belongs to
  std::vector<std::string> arguments;  // slipguard's arguments; the runner adds `--out WORKDIR`
  std::string output;                  // its output folder, relative to DIR
  std::string fingerprint;             // of the arguments and the inputs' description: a done
                                       // marker with another fingerprint is from another plan
  std::uintmax_t inputBytes = 0;       // size of its input files: the runners start big tasks
                                       // first, so one long task does not end a pool's run alone
};

/// Indices of `tasks` ordered by inputBytes, largest first (ties in plan order).
std::vector<std::size_t> largestFirst(const std::vector<CampaignTask>& tasks, std::vector<std::size_t> indices);

struct CampaignPlan {
  std::string dir;        // the campaign folder, absolute
  std::string manifest;   // absolute
  std::vector<CampaignSession> sessions;  // solveConfig holds the config file's path here
  std::vector<CampaignTask> tasks;
  SlurmOptions slurm;
};

/// Plans `manifest` into `dir`: writes each session's solve configuration and plan.yaml
/// (atomically), and returns the plan. One task per session: `solve CONFIG`.
CampaignPlan writeCampaignPlan(const CampaignManifest& manifest, const std::string& dir);

/// Reads DIR/.campaign/plan.yaml; throws slipguard::Error when DIR is not a campaign folder.
CampaignPlan readCampaignPlan(const std::string& dir);

/// Paths of the layout above.
std::string campaignStateDir(const std::string& dir);  // DIR/.campaign
std::string taskWorkDir(const CampaignPlan& plan, const CampaignTask& task);
std::string taskLogFile(const CampaignPlan& plan, const CampaignTask& task);
std::string taskMarker(const CampaignPlan& plan, const CampaignTask& task, const std::string& kind);  // running|done|failed
std::string taskOutputDir(const CampaignPlan& plan, const CampaignTask& task);
std::string campaignSlurmDir(const CampaignPlan& plan);

/// 64-bit FNV-1a of `text` as 16 hex digits (stable across builds and machines).
std::string fingerprintOf(const std::string& text);

}  // namespace slipguard::io
