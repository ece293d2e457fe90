#include "slipguard/io/campaign_task_runner.h"

#include "slipguard/core/error.h"
#include "slipguard/io/child_process.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>

namespace slipguard::io {
namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t g_child = 0;

void forwardSignal(int sig) {
  if (g_child > 0) ::kill(static_cast<pid_t>(g_child), sig);
}

// Passes termination signals to the running command while it lives; restores on destruction.
class SignalForwarding {
 public:
  explicit SignalForwarding(pid_t child) {
    g_child = child;
    struct sigaction sa {};
    sa.sa_handler = forwardSignal;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &sa, &old_[i]);
  }
  ~SignalForwarding() {
    for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &old_[i], nullptr);
    g_child = 0;
  }
  SignalForwarding(const SignalForwarding&) = delete;
  SignalForwarding& operator=(const SignalForwarding&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGHUP};
  struct sigaction old_[3];
};

// The task's lock: an open descriptor of its running marker with flock held (-1: not taken).
int takeLock(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot open the task's lock", path);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

void writeRunningNote(int fd, pid_t child) {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const std::string note = "runner " + std::to_string(::getpid()) + "\nchild " + std::to_string(child) + "\nhost " + host + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, note.data(), note.size(), 0);
}

void removeIfPresent(const std::string& path) {
  std::error_code ec;
  fs::remove_all(path, ec);
  if (ec) throw Error("cannot remove a stale file: " + ec.message(), path);
}

struct Descriptor {
  int fd;
  ~Descriptor() { ::close(fd); }
};

}  // namespace

TaskStatus runCampaignTask(const CampaignPlan& plan, const CampaignTask& task, const std::string& binary) {
  const std::string running = taskMarker(plan, task, "running");
  const int lock = takeLock(running);
  if (lock < 0) return taskStatus(plan, task);  // another runner has it
  const Descriptor unlock{lock};
  const TaskStatus before = taskStatus(plan, task, true);
  if (before.state == TaskState::Done) {
    fs::remove(running);
    return before;
  }

  // Whatever an earlier, unfinished run left is not trusted.
  const std::string work = taskWorkDir(plan, task), output = taskOutputDir(plan, task);
  for (const std::string& stale : {taskMarker(plan, task, "done"), taskMarker(plan, task, "failed"), work, output})
    removeIfPresent(stale);

  std::vector<std::string> argv{binary, "--quiet"};
  argv.insert(argv.end(), task.arguments.begin(), task.arguments.end());
  argv.insert(argv.end(), {"--out", work});
  const auto start = std::chrono::steady_clock::now();
  const double startedUnix = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  ChildExit exit;
  std::string reason;
  try {
    const pid_t child = startChild(argv, {taskLogFile(plan, task), true});
    writeRunningNote(lock, child);
    const SignalForwarding forwarding(child);
    exit = waitChild(child);
    reason = exit.describe();
  } catch (const Error& e) {
    reason = e.what();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  bool published = false;
  if (exit.ok() && !fs::is_directory(work)) {
    reason = "the command wrote no output folder " + work;
  } else if (exit.ok()) {
    std::error_code ec;
    fs::rename(work, output, ec);
    if (ec) reason = "cannot move " + work + " to " + output + ": " + ec.message();
    published = !ec;
  }
  if (published) {
    writeTaskMarker(taskMarker(plan, task, "done"), task.fingerprint, seconds, "", startedUnix);
  } else {
    removeIfPresent(work);
    writeTaskMarker(taskMarker(plan, task, "failed"), task.fingerprint, seconds, reason, startedUnix);
  }
  fs::remove(running);  // still locked: nobody saw it free before the marker existed
  return taskStatus(plan, task, true);
}

}  // namespace slipguard::io
