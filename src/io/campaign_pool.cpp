#include "slipguard/io/campaign_pool.h"

#include "slipguard/core/error.h"
#include "slipguard/io/child_process.h"

#include <map>

namespace slipguard::io {

void runLocalPool(const CampaignPlan& plan, const std::vector<std::size_t>& indices, int jobs,
                  const WorkerCommand& worker, const TaskFinished& finished) {
  if (jobs < 1) throw Error("campaign: -j must be at least 1");
  std::map<pid_t, std::size_t> active;  // worker pid -> task index
  std::size_t next = 0;
  while (next < indices.size() || !active.empty()) {
    while (next < indices.size() && static_cast<int>(active.size()) < jobs) {
      const std::size_t index = indices[next++];
      active[startChild(worker(index), {"", true})] = index;
    }
    ChildExit exit;
    const pid_t pid = waitAnyChild(exit);
    if (pid < 0) throw Error("campaign: lost track of the worker processes");
    const auto it = active.find(pid);
    if (it == active.end()) continue;  // not one of ours
    const CampaignTask& task = plan.tasks[it->second];
    active.erase(it);
    finished(task, taskStatus(plan, task));
  }
}

}  // namespace slipguard::io
