#pragma once
// Child processes for campaigns: start a program with an argument vector (no shell), its output
// into a log file, tied to the parent's life (Linux PR_SET_PDEATHSIG), and wait for it.
#include <sys/types.h>

#include <string>
#include <vector>

namespace slipguard::io {

struct ChildStart {
  std::string outputPath;       // stdout and stderr go here (truncated); empty: inherited
  bool dieWithParent = true;    // SIGKILL the child when the process that started it dies
};

/// How a child ended.
struct ChildExit {
  int exitCode = -1;   // 0..255 when it exited
  int signal = 0;      // the signal that killed it, 0 when it exited
  bool ok() const { return signal == 0 && exitCode == 0; }
  /// "exit code 1", "killed by signal 9 (Killed)".
  std::string describe() const;
};

/// Starts argv[0] (an absolute path, or looked up on PATH) with `argv`; throws slipguard::Error
/// when it cannot be started (the program is missing or not executable).
pid_t startChild(const std::vector<std::string>& argv, const ChildStart& how = {});

/// Waits for `pid` (retrying on EINTR).
ChildExit waitChild(pid_t pid);

/// Waits for any child of this process; returns its pid (-1 when there is none) and its end.
pid_t waitAnyChild(ChildExit& exit);

/// The running executable (/proc/self/exe), for starting the same slipguard as a child.
std::string currentExecutable();

}  // namespace slipguard::io
