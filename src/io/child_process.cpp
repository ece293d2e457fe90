#include "slipguard/io/child_process.h"

#include "slipguard/core/error.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

namespace slipguard::io {
namespace {

ChildExit fromStatus(int status) {
  ChildExit e;
  if (WIFEXITED(status)) e.exitCode = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  return e;
}

}  // namespace

std::string ChildExit::describe() const {
  if (signal != 0) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exit code " + std::to_string(exitCode);
}

pid_t startChild(const std::vector<std::string>& argv, const ChildStart& how) {
  if (argv.empty()) throw Error("startChild: no program given");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // A pipe closed on exec tells the parent whether exec succeeded (errno written otherwise).
  int status[2];
  if (::pipe2(status, O_CLOEXEC) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(status[0]), ::close(status[1]);
    throw Error(std::string("cannot fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(status[0]);
    // Only async-signal-safe calls from here to exec.
    if (how.dieWithParent) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    }
    if (!how.outputPath.empty()) {
      const int fd = ::open(how.outputPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) {
        const int err = errno;
        (void)!::write(status[1], &err, sizeof err);
        ::_exit(127);
      }
      ::dup2(fd, 1), ::dup2(fd, 2), ::close(fd);
      const int null = ::open("/dev/null", O_RDONLY);
      if (null >= 0) ::dup2(null, 0), ::close(null);
    }
    ::execvp(args[0], args.data());
    const int err = errno;
    (void)!::write(status[1], &err, sizeof err);
    ::_exit(127);
  }
  ::close(status[1]);
  int err = 0;
  ssize_t n;
  while ((n = ::read(status[0], &err, sizeof err)) < 0 && errno == EINTR) {
  }
  ::close(status[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    waitChild(pid);
    throw Error("cannot start " + argv[0] + (how.outputPath.empty() ? "" : " (output to " + how.outputPath + ")") +
                ": " + std::strerror(err));
  }
  return pid;
}

ChildExit waitChild(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return {};
  }
  return fromStatus(status);
}

pid_t waitAnyChild(ChildExit& exit) {
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, 0)) < 0) {
    if (errno != EINTR) return -1;
  }
  exit = fromStatus(status);
  return pid;
}

std::string currentExecutable() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot read /proc/self/exe: " + ec.message());
  return exe.string();
}

}  // namespace slipguard::io
