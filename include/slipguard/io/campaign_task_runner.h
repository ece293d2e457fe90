#pragma once
// Runs one campaign task, the same way whether a local pool or a Slurm array element started
// it: holds the task's lock, runs its command as a child (its own log, its own failure), and
// publishes the outputs atomically: written into a work folder that is renamed onto the output
// folder when the command succeeded, and only then the done marker. A runner killed at any
// point leaves nothing that counts as done, and the next run starts the task afresh.
#include "slipguard/io/campaign_task_state.h"

#include <string>

namespace slipguard::io {

/// Runs `task` with `binary` (the slipguard executable) unless it is done already or another
/// runner holds it (then returns that status without doing anything). SIGTERM, SIGINT and SIGHUP
/// are passed on to the command, whose end is recorded as the failure's reason.
TaskStatus runCampaignTask(const CampaignPlan& plan, const CampaignTask& task, const std::string& binary);

}  // namespace slipguard::io
