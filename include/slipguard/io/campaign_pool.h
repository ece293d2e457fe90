#pragma once
// The local runner of a campaign: a pool of at most N worker processes, each running one task
// (a worker is an ordinary command line, e.g. `slipguard campaign run-task DIR --index I`), the
// next task started as soon as one ends. A failed task never stops the others.
#include "slipguard/io/campaign_task_state.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace slipguard::io {

/// The worker command line for task `index` of the plan.
using WorkerCommand = std::function<std::vector<std::string>(std::size_t index)>;
/// Told of each task as its worker ends, with the task's status read from its markers.
using TaskFinished = std::function<void(const CampaignTask& task, const TaskStatus& status)>;

/// Runs the tasks `indices` of `plan` with at most `jobs` (>= 1) workers at once; returns when
/// all have ended. A worker that ends without a marker (killed) is reported as its markers say
/// (pending, interrupted).
void runLocalPool(const CampaignPlan& plan, const std::vector<std::size_t>& indices, int jobs,
                  const WorkerCommand& worker, const TaskFinished& finished);

}  // namespace slipguard::io
