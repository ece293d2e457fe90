#pragma once
// The Slurm runner of a campaign: one `sbatch --array` job whose element I runs task I of the
// plan ($SLURM_ARRAY_TASK_ID indexes plan.yaml's task list), with the per-task partition, time,
// memory and CPUs given. The job id is recorded in DIR/.campaign/slurm/jobs.txt.
#include "slipguard/io/campaign_plan.h"

#include <cstddef>
#include <string>
#include <vector>

namespace slipguard::io {

struct SlurmSubmission {
  std::string jobId;
  std::string array;  // sbatch's --array list, e.g. "0-3,5"
};

/// "0-3,5" for {0, 1, 2, 3, 5} (sorted, unique).
std::string slurmArrayList(const std::vector<std::size_t>& indices);

/// Writes DIR/.campaign/slurm/array.sh, whose element runs `worker` + its index, and submits it
/// with `sbatch` (from PATH; $SLURM_CONF etc. as in the environment), records the job id, and
/// with `wait` returns only when every element has ended (waitForSlurmJob). Throws slipguard::Error naming sbatch's message when
/// the submission is refused.
SlurmSubmission submitSlurmArray(const CampaignPlan& plan, const std::vector<std::size_t>& indices,
                                 const SlurmOptions& options, const std::vector<std::string>& worker, bool wait);

/// Returns when no element of job `jobId` is pending or running any more (polls squeue).
void waitForSlurmJob(const CampaignPlan& plan, const std::string& jobId);

/// The id of the last job submitted for this campaign ("" when none).
std::string lastSlurmJob(const CampaignPlan& plan);

}  // namespace slipguard::io
