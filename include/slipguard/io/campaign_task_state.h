#pragma once
// Where a campaign task stands, from its markers alone (no daemon, no database: GNU parallel's
// joblog idea). A task is
//   done     its done marker (written last, atomically) carries the plan's fingerprint and its
//            output folder exists;
//   running  a runner holds the lock on its running marker (flock: released by the kernel when
//            the runner dies however it dies, so a killed task never looks running);
//   failed   its failed marker, of the plan's fingerprint, says why (the log's tail is shown with it);
//   pending  none of these (`interrupted` when a runner left a work folder or running marker).
#include "slipguard/io/campaign_plan.h"

#include <string>
#include <vector>

namespace slipguard::io {

enum class TaskState { Pending, Running, Done, Failed };

/// "pending", "running", "done", "failed".
const char* taskStateName(TaskState state);

struct TaskStatus {
  TaskState state = TaskState::Pending;
  std::string reason;     // failed: how it ended ("exit code 1", "killed by signal 15 (Terminated)")
  double seconds = 0.0;   // done / failed: the command's wall time
  double startedUnix = 0.0;  // done / failed: when it started (seconds since 1970, the runner's clock)
  bool interrupted = false;
};

/// `lockHeld`: the caller is the task's runner (flock is per open file, so its own lock would
/// read as another runner's).
TaskStatus taskStatus(const CampaignPlan& plan, const CampaignTask& task, bool lockHeld = false);

/// The last `lines` non-empty lines of a task's log (empty when it has none).
std::vector<std::string> taskLogTail(const CampaignPlan& plan, const CampaignTask& task, std::size_t lines = 5);

/// Writes a marker through AtomicFile: `fingerprint`, `seconds`, `started` (when > 0) and `reason`
/// (when given) lines.
void writeTaskMarker(const std::string& path, const std::string& fingerprint, double seconds, const std::string& reason,
                     double startedUnix = 0.0);

}  // namespace slipguard::io
