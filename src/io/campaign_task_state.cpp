#include "slipguard/io/campaign_task_state.h"

#include "slipguard/io/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <map>

namespace slipguard::io {
namespace {

namespace fs = std::filesystem;

// A marker's "key value" lines.
std::map<std::string, std::string> readMarker(const std::string& path) {
  std::map<std::string, std::string> fields;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space != std::string::npos) fields[line.substr(0, space)] = line.substr(space + 1);
  }
  return fields;
}

double numberOf(const std::map<std::string, std::string>& m, const std::string& key) {
  const auto it = m.find(key);
  if (it == m.end()) return 0.0;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return 0.0;
  }
}

// True when another process holds the lock of `path` (it is running the task).
bool lockedByRunner(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

}  // namespace

const char* taskStateName(TaskState state) {
  switch (state) {
    case TaskState::Running: return "running";
    case TaskState::Done: return "done";
    case TaskState::Failed: return "failed";
    case TaskState::Pending: break;
  }
  return "pending";
}

TaskStatus taskStatus(const CampaignPlan& plan, const CampaignTask& task, bool lockHeld) {
  TaskStatus s;
  const std::string running = taskMarker(plan, task, "running");
  if (!lockHeld && lockedByRunner(running)) {
    s.state = TaskState::Running;
    return s;
  }
  const std::string done = taskMarker(plan, task, "done");
  if (fs::exists(done)) {
    const auto m = readMarker(done);
    const auto fp = m.find("fingerprint");
    if (fp != m.end() && fp->second == task.fingerprint && fs::is_directory(taskOutputDir(plan, task))) {
      s.state = TaskState::Done;
      s.seconds = numberOf(m, "seconds");
      s.startedUnix = numberOf(m, "started");
      return s;
    }
  }
  const std::string failed = taskMarker(plan, task, "failed");
  if (fs::exists(failed)) {
    const auto m = readMarker(failed);
    const auto fp = m.find("fingerprint");
    if (fp == m.end() || fp->second != task.fingerprint) return s;  // another plan's failure: to run
    s.state = TaskState::Failed;
    s.seconds = numberOf(m, "seconds");
    s.startedUnix = numberOf(m, "started");
    const auto r = m.find("reason");
    s.reason = r == m.end() ? "unknown" : r->second;
    return s;
  }
  s.interrupted = (!lockHeld && fs::exists(running)) || fs::exists(taskWorkDir(plan, task));
  return s;
}

std::vector<std::string> taskLogTail(const CampaignPlan& plan, const CampaignTask& task, std::size_t lines) {
  std::ifstream in(taskLogFile(plan, task));
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  return {tail.begin(), tail.end()};
}

void writeTaskMarker(const std::string& path, const std::string& fingerprint, double seconds, const std::string& reason,
                     double startedUnix) {
  AtomicFile f(path);
  f.stream() << "fingerprint " << fingerprint << "\nseconds " << seconds << "\n";
  if (startedUnix > 0) f.stream() << std::fixed << "started " << startedUnix << "\n" << std::defaultfloat;
  if (!reason.empty()) f.stream() << "reason " << reason << "\n";
  f.commit();
}

}  // namespace slipguard::io
