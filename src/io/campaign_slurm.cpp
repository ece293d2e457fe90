#include "slipguard/io/campaign_slurm.h"

#include "slipguard/core/error.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/child_process.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace slipguard::io {
namespace {

std::string shellQuoted(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace

std::string slurmArrayList(const std::vector<std::size_t>& indices) {
  std::vector<std::size_t> v = indices;
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  std::string list;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    list += (list.empty() ? "" : ",") + std::to_string(v[i]) + (j > i ? "-" + std::to_string(v[j]) : "");
    i = j + 1;
  }
  return list;
}

SlurmSubmission submitSlurmArray(const CampaignPlan& plan, const std::vector<std::size_t>& indices,
                                 const SlurmOptions& options, const std::vector<std::string>& worker, bool wait) {
  if (indices.empty()) throw Error("campaign: no task to submit");
  const std::string dir = campaignSlurmDir(plan);
  ensureDirectory(dir);
  const std::string script = dir + "/array.sh";
  {
    AtomicFile f(script);
    f.stream() << "#!/bin/sh\n# slipguard campaign: array element I runs task I of " << plan.dir
               << "/.campaign/plan.yaml\nexec";
    for (const std::string& a : worker) f.stream() << " " << shellQuoted(a);
    f.stream() << " \"$SLURM_ARRAY_TASK_ID\"\n";
    f.commit();
  }
  ::chmod(script.c_str(), 0755);

  SlurmSubmission s;
  s.array = slurmArrayList(indices);
  std::vector<std::string> argv{"sbatch", "--parsable", "--array=" + s.array, "--job-name=slipguard-campaign",
                                "--output=" + dir + "/%A_%a.out", "--chdir=" + plan.dir};
  if (!options.partition.empty()) argv.push_back("--partition=" + options.partition);
  if (!options.time.empty()) argv.push_back("--time=" + options.time);
  if (!options.memPerTask.empty()) argv.push_back("--mem=" + options.memPerTask);
  if (options.cpusPerTask > 0) argv.push_back("--cpus-per-task=" + std::to_string(options.cpusPerTask));
  argv.push_back(script);

  const std::string out = dir + "/sbatch.out";
  ChildExit exit;
  try {
    exit = waitChild(startChild(argv, {out, false}));
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (--slurm needs Slurm's sbatch and squeue on PATH)");
  }
  const std::string text = readAll(out);
  std::istringstream lines(text);
  std::string first;
  std::getline(lines, first);
  s.jobId = first.substr(0, first.find(';'));  // --parsable: "ID" or "ID;CLUSTER"
  const bool numeric = !s.jobId.empty() && s.jobId.find_first_not_of("0123456789") == std::string::npos;
  if (!numeric) throw Error("sbatch refused the campaign's array job (" + exit.describe() + "): " + text, script);
  std::ofstream(dir + "/jobs.txt", std::ios::app) << s.jobId << " array=" << s.array << " submitted=" << utcNow() << "\n";
  if (wait) waitForSlurmJob(plan, s.jobId);
  return s;
}

void waitForSlurmJob(const CampaignPlan& plan, const std::string& jobId) {
  // squeue lists the job's elements while any is pending or running; once all have ended it
  // prints nothing (or, after MinJobAge, refuses the id). sbatch --wait would do the same but
  // polls at growing intervals of up to a minute.
  const std::string out = campaignSlurmDir(plan) + "/squeue.out";
  for (;;) {
    const ChildExit exit = waitChild(startChild({"squeue", "--noheader", "--jobs=" + jobId, "--format=%i"}, {out, false}));
    const std::string text = readAll(out);
    if (!exit.ok() || text.find_first_not_of(" \n") == std::string::npos) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

std::string lastSlurmJob(const CampaignPlan& plan) {
  std::ifstream in(campaignSlurmDir(plan) + "/jobs.txt");
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line.substr(0, line.find(' '));
  return last;
}

}  // namespace slipguard::io
