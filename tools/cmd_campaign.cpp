// `slipguard campaign MANIFEST.yaml -o DIR`: many sessions solved as independent tasks, by a
// local process pool (--local -j N, the default) or as one Slurm array job (--slurm), resumable:
// a rerun runs only what is not done. `campaign status DIR` tells where each task stands;
// `campaign run-task DIR --index I` is what a pool worker or an array element runs.
// Manifest format: io/campaign_manifest.h and README "Campaigns".
#include "command_registry.h"
#include "plot_script.h"

#include "slipguard/core/error.h"
#include "slipguard/io/campaign_manifest.h"
#include "slipguard/io/campaign_plan.h"
#include "slipguard/io/campaign_pool.h"
#include "slipguard/io/campaign_slurm.h"
#include "slipguard/io/campaign_summary.h"
#include "slipguard/io/campaign_task_runner.h"
#include "slipguard/io/child_process.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

namespace {

using namespace slipguard;

struct CampaignOptions {
  std::string manifest, out;
  bool local = false, slurm = false, wait = false, noPlot = false;
  int jobs = 0;
  io::SlurmOptions slurmOptions;
  std::string statusDir, runDir;
  std::size_t runIndex = 0;
  bool runSummary = false;
};

std::vector<std::string> workerCommand(const io::CampaignPlan& plan, bool summary) {
  std::vector<std::string> argv{io::currentExecutable(), "--quiet", "campaign", "run-task", plan.dir};
  if (summary) argv.push_back("--summary");
  argv.push_back("--index");
  return argv;
}

void writeSummary(const io::CampaignPlan& plan, bool plot) {
  const auto rows = io::summarizeCampaign(plan);
  io::writeCampaignSummary(plan, rows);
  std::printf("campaign: wrote %s/campaign_summary.{csv,json}\n", plan.dir.c_str());
  if (plot && cli::runPlotScript("plot_campaign.py", {plan.dir}))
    std::printf("campaign: wrote %s/campaign_summary.png\n", plan.dir.c_str());
}

struct Counts {
  std::size_t done = 0, running = 0, failed = 0, pending = 0;
};

Counts countStates(const io::CampaignPlan& plan) {
  Counts c;
  for (const auto& t : plan.tasks) {
    switch (io::taskStatus(plan, t).state) {
      case io::TaskState::Done: ++c.done; break;
      case io::TaskState::Running: ++c.running; break;
      case io::TaskState::Failed: ++c.failed; break;
      case io::TaskState::Pending: ++c.pending; break;
    }
  }
  return c;
}

std::string countsText(const Counts& c) {
  return std::to_string(c.done) + " done, " + std::to_string(c.running) + " running, " + std::to_string(c.failed) +
         " failed, " + std::to_string(c.pending) + " pending";
}

void printFinished(const io::CampaignPlan& plan, const io::CampaignTask& task, const io::TaskStatus& s) {
  if (s.state == io::TaskState::Done) {
    std::printf("campaign: %s done in %.2f s\n", task.id.c_str(), s.seconds);
  } else {
    const auto tail = io::taskLogTail(plan, task, 1);
    std::printf("campaign: %s %s%s%s%s (log: %s)\n", task.id.c_str(), io::taskStateName(s.state),
                s.reason.empty() ? "" : ": ", s.reason.c_str(), tail.empty() ? "" : ("; " + tail.back()).c_str(),
                io::taskLogFile(plan, task).c_str());
  }
  std::fflush(stdout);
}

void runCampaign(const CampaignOptions& o) {
  if (o.manifest.empty() || o.out.empty())
    throw Error("campaign: give the manifest and the campaign folder: slipguard campaign MANIFEST.yaml -o DIR");
  const io::CampaignManifest manifest = io::readCampaignManifest(o.manifest);
  const io::CampaignPlan plan = io::writeCampaignPlan(manifest, o.out);
  std::vector<std::size_t> todo;
  std::size_t done = 0, busy = 0;
  for (std::size_t i = 0; i < plan.tasks.size(); ++i) {
    const io::TaskState s = io::taskStatus(plan, plan.tasks[i]).state;
    if (s == io::TaskState::Done) ++done;
    else if (s == io::TaskState::Running) ++busy;  // another campaign process has it
    else todo.push_back(i);
  }
  todo = io::largestFirst(plan.tasks, todo);
  std::printf("campaign: %zu tasks: %zu done already, %zu running elsewhere, %zu to run\n", plan.tasks.size(), done, busy,
              todo.size());
  std::fflush(stdout);

  if (o.slurm && !todo.empty()) {
    io::SlurmOptions s = plan.slurm;
    if (!o.slurmOptions.partition.empty()) s.partition = o.slurmOptions.partition;
    if (!o.slurmOptions.time.empty()) s.time = o.slurmOptions.time;
    if (!o.slurmOptions.memPerTask.empty()) s.memPerTask = o.slurmOptions.memPerTask;
    if (o.slurmOptions.cpusPerTask > 0) s.cpusPerTask = o.slurmOptions.cpusPerTask;
    const io::SlurmSubmission job = io::submitSlurmArray(plan, todo, s, workerCommand(plan, !o.wait), o.wait);
    std::printf("campaign: Slurm job %s, array %s (recorded in %s/jobs.txt)\n", job.jobId.c_str(), job.array.c_str(),
                io::campaignSlurmDir(plan).c_str());
    if (!o.wait) {
      std::printf("campaign: the last task to end writes the summary; see slipguard campaign status %s\n", plan.dir.c_str());
      return;
    }
    for (const std::size_t i : todo) printFinished(plan, plan.tasks[i], io::taskStatus(plan, plan.tasks[i]));
  } else if (!todo.empty()) {
    const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    std::printf("campaign: local pool of %d\n", jobs);
    io::runLocalPool(plan, todo, jobs, [&](std::size_t i) {
      auto argv = workerCommand(plan, false);
      argv.push_back(std::to_string(i));
      return argv;
    }, [&](const io::CampaignTask& task, const io::TaskStatus& s) { printFinished(plan, task, s); });
  }
  writeSummary(plan, !o.noPlot);
  const Counts c = countStates(plan);
  std::printf("campaign: %s\n", countsText(c).c_str());
  if (c.failed + c.pending + c.running > 0)
    throw Error("campaign: " + std::to_string(c.failed) + " of " + std::to_string(plan.tasks.size()) + " tasks failed" +
                (c.pending + c.running ? ", " + std::to_string(c.pending + c.running) + " did not finish" : std::string()) +
                " (the others finished); their reasons: slipguard campaign status " + plan.dir);
}

// "runner PID on HOST" from a running marker (the runner writes it once its command started).
std::string runnerOf(const io::CampaignPlan& plan, const io::CampaignTask& task) {
  std::ifstream in(io::taskMarker(plan, task, "running"));
  std::string key, value, runner, host;
  while (in >> key >> value) {
    if (key == "runner") runner = value;
    if (key == "host") host = value;
  }
  return runner.empty() ? "starting" : "runner " + runner + " on " + host;
}

void showStatus(const std::string& dir) {
  const io::CampaignPlan plan = io::readCampaignPlan(dir);
  const std::string job = io::lastSlurmJob(plan);
  std::printf("campaign %s: %zu tasks: %s%s\n", plan.dir.c_str(), plan.tasks.size(), countsText(countStates(plan)).c_str(),
              job.empty() ? "" : ("; last Slurm job " + job).c_str());
  std::size_t width = 4;
  for (const auto& t : plan.tasks) width = std::max(width, t.id.size());
  for (const auto& t : plan.tasks) {
    const io::TaskStatus s = io::taskStatus(plan, t);
    std::printf("%-*s  %-7s", static_cast<int>(width), t.id.c_str(), io::taskStateName(s.state));
    if (s.state == io::TaskState::Done) std::printf("  %.2f s", s.seconds);
    if (s.state == io::TaskState::Running) std::printf("  %s", runnerOf(plan, t).c_str());
    if (s.state == io::TaskState::Pending && s.interrupted) std::printf("  interrupted (a run ended without finishing it)");
    if (s.state == io::TaskState::Failed) std::printf("  %s after %.2f s; log %s", s.reason.c_str(), s.seconds, io::taskLogFile(plan, t).c_str());
    std::printf("\n");
    if (s.state == io::TaskState::Failed)
      for (const std::string& line : io::taskLogTail(plan, t, 5)) std::printf("%*s| %s\n", static_cast<int>(width) + 2, "", line.c_str());
  }
}

// One task; with `summary`, the runner that finds every task ended writes the campaign summary.
int runTask(const CampaignOptions& o) {
  const io::CampaignPlan plan = io::readCampaignPlan(o.runDir);
  if (o.runIndex >= plan.tasks.size())
    throw Error("campaign run-task: index " + std::to_string(o.runIndex) + " out of range (the plan has " +
                std::to_string(plan.tasks.size()) + " tasks)", plan.dir);
  const io::TaskStatus s = io::runCampaignTask(plan, plan.tasks[o.runIndex], io::currentExecutable());
  if (o.runSummary) {
    const Counts c = countStates(plan);
    if (c.running == 0 && c.pending == 0) {
      const std::string lock = io::campaignStateDir(plan.dir) + "/summary.lock";
      const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd >= 0 && ::flock(fd, LOCK_EX) == 0) writeSummary(plan, true);
      if (fd >= 0) ::close(fd);
    }
  }
  // Running: another runner has the task (a second submission over the same folder): not a failure.
  return s.state == io::TaskState::Done || s.state == io::TaskState::Running ? 0 : 1;
}

void setupCampaign(CLI::App& app) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* cmd = app.add_subcommand(
      "campaign", "Solve many sessions (a manifest) as independent, resumable tasks: a local process pool (--local -j N, "
                  "the default) or one Slurm array job (--slurm); DIR/NAME/ per session and DIR/campaign_summary.{csv,json,png}");
  cmd->add_option("manifest", o->manifest, "Campaign manifest YAML (README \"Campaigns\")")->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "Campaign folder (created; a rerun into it runs only what is not done)");
  auto* local = cmd->add_flag("--local", o->local, "Run the tasks here, in a pool of -j processes (the default)");
  auto* jobs = cmd->add_option("-j,--jobs", o->jobs, "Local pool size (default: the number of CPUs)")->check(CLI::Range(1, 1024));
  auto* slurm = cmd->add_flag("--slurm", o->slurm, "Submit one sbatch --array job over the tasks not done");
  local->excludes(slurm);
  jobs->excludes(slurm);
  cmd->add_option("--partition", o->slurmOptions.partition, "Slurm partition (overrides the manifest's slurm.partition)")->needs(slurm);
  cmd->add_option("--time", o->slurmOptions.time, "Slurm time limit per task, e.g. 00:30:00 (overrides slurm.time)")->needs(slurm);
  cmd->add_option("--mem", o->slurmOptions.memPerTask, "Slurm memory per task, e.g. 2G (overrides slurm.mem_per_task)")->needs(slurm);
  cmd->add_option("--cpus-per-task", o->slurmOptions.cpusPerTask, "Slurm CPUs per task (overrides slurm.cpus_per_task)")
      ->check(CLI::Range(1, 1024))->needs(slurm);
  cmd->add_flag("--wait", o->wait, "With --slurm: wait for the job to end, then write the summary here")->needs(slurm);
  cmd->add_flag("--no-plot", o->noPlot, "No campaign_summary.png");

  CLI::App* status = cmd->add_subcommand("status", "Each task: done / running / failed (with its reason and log tail) / pending");
  status->add_option("dir", o->statusDir, "Campaign folder")->required()->check(CLI::ExistingDirectory);
  CLI::App* run = cmd->add_subcommand("run-task", "Run one task of a campaign folder (what a pool worker or a Slurm array element runs)");
  run->add_option("dir", o->runDir, "Campaign folder")->required()->check(CLI::ExistingDirectory);
  run->add_option("--index", o->runIndex, "Task index in .campaign/plan.yaml ($SLURM_ARRAY_TASK_ID)")->required();
  run->add_flag("--summary", o->runSummary, "When every task has ended, write the campaign summary");
  cmd->require_subcommand(0, 1);

  status->callback([o] { showStatus(o->statusDir); });
  run->callback([o] {
    if (runTask(*o) != 0) std::exit(1);  // the task's failure is recorded; the exit tells Slurm
  });
  cmd->callback([o, status, run] {
    if (status->parsed() || run->parsed()) return;
    runCampaign(*o);
  });
}

const bool registered = slipguard::cli::registerCommand("campaign", setupCampaign);

}  // namespace
