#pragma once
// Child processes for the benchmarks that run programs end to end (solve_bench): run one with a
// timeout and its output in a log, its wall time and peak memory (wait4 ru_maxrss), the median
// of repeated runs, and small text helpers for the logs and summary.json.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace slipguard::bench {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RunResult {
  bool ok = false;
  bool timedOut = false;
  int exitCode = -1;
  double wallSeconds = 0;
  double cpuSeconds = 0;  // user + system time of the child and its threads (wait4 rusage)
  double maxRssMb = 0;  // this child's peak resident set (wait4 rusage ru_maxrss, KiB on Linux)
  std::string log;      // stdout + stderr file
};

/// Runs argv[0] (searched in PATH) with stdout and stderr into `logPath`; kills it (that pid only)
/// after `timeoutSeconds`.
inline RunResult runChild(const std::vector<std::string>& args, const std::string& logPath, double timeoutSeconds) {
  RunResult r;
  r.log = logPath;
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const auto start = Clock::now();
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    std::fprintf(stderr, "solve_bench: cannot start %s: %s\n", argv[0], std::strerror(rc));
    return r;
  }
  int status = 0;
  struct rusage usage {};
  for (;;) {
    const pid_t w = wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) {
      std::fprintf(stderr, "solve_bench: wait4: %s\n", std::strerror(errno));
      return r;
    }
    if (!r.timedOut && std::chrono::duration<double>(Clock::now() - start).count() > timeoutSeconds) {
      r.timedOut = true;
      kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  r.maxRssMb = usage.ru_maxrss / 1024.0;
  r.cpuSeconds = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.ok = !r.timedOut && WIFEXITED(status) && r.exitCode == 0;
  return r;
}

inline std::string tail(const std::string& path, std::size_t bytes = 600) {
  std::ifstream in(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.size() > bytes) s = s.substr(s.size() - bytes);
  std::replace(s.begin(), s.end(), '\r', '\n');
  return s;
}

inline std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A number after "key": in a JSON text (the first occurrence), or nullopt.
inline std::optional<double> jsonNumber(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return std::nullopt;
  const char* p = json.c_str() + at + key.size() + 3;
  char* end = nullptr;
  const double v = std::strtod(p, &end);
  if (end == p) return std::nullopt;
  return v;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Median over `repeats` runs; NaN if any run failed. Memory: the largest peak of the runs.
/// cpuSeconds: the median CPU time (less sensitive than wall time to other jobs on the machine).
struct Timed {
  bool ok = false;
  bool timedOut = false;  // then `seconds` is the timeout: a lower bound
  double seconds = 0, minSeconds = 0, maxSeconds = 0, maxRssMb = 0, cpuSeconds = 0;
  double lastSeconds = 0;  // wall time of the last run (the one whose outputs are left)
  int runs = 0;
  std::string error;
};

inline Timed timeRuns(int repeats, const std::function<RunResult(int)>& once) {
  Timed t;
  std::vector<double> s, cpu;
  for (int i = 0; i < repeats; ++i) {
    const RunResult r = once(i);
    if (!r.ok) {
      t.error = r.timedOut ? "timed out" : "exit code " + std::to_string(r.exitCode) + ", log " + r.log;
      t.timedOut = r.timedOut;
      if (r.timedOut) t.seconds = r.wallSeconds, t.maxRssMb = r.maxRssMb;
      if (!r.timedOut) std::fprintf(stderr, "solve_bench: failed (%s); end of the log:\n%s\n", t.error.c_str(), tail(r.log).c_str());
      return t;
    }
    s.push_back(r.wallSeconds);
    cpu.push_back(r.cpuSeconds);
    t.maxRssMb = std::max(t.maxRssMb, r.maxRssMb);
  }
  t.ok = true;
  t.runs = repeats;
  t.seconds = median(s);
  t.cpuSeconds = median(cpu);
  t.lastSeconds = s.back();
  t.minSeconds = *std::min_element(s.begin(), s.end());
  t.maxSeconds = *std::max_element(s.begin(), s.end());
  return t;
}

/// Several measurements repeated in turn (job 0, 1, ..., then again), so that a change in the
/// machine's load during the bench falls on all of them alike and their ratios stay fair. A job
/// that fails is reported as timeRuns does and not run again.
inline std::vector<Timed> timeInterleaved(int repeats, const std::vector<std::function<RunResult(int)>>& jobs) {
  std::vector<Timed> out(jobs.size());
  std::vector<std::vector<double>> seconds(jobs.size()), cpu(jobs.size());
  std::vector<bool> failed(jobs.size(), false);
  for (int i = 0; i < repeats; ++i)
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      if (failed[j]) continue;
      const RunResult r = jobs[j](i);
      Timed& t = out[j];
      if (!r.ok) {
        failed[j] = true;
        t.error = r.timedOut ? "timed out" : "exit code " + std::to_string(r.exitCode) + ", log " + r.log;
        t.timedOut = r.timedOut;
        if (r.timedOut) t.seconds = r.wallSeconds, t.maxRssMb = r.maxRssMb;
        if (!r.timedOut) std::fprintf(stderr, "solve_bench: failed (%s); end of the log:\n%s\n", t.error.c_str(), tail(r.log).c_str());
        continue;
      }
      seconds[j].push_back(r.wallSeconds);
      cpu[j].push_back(r.cpuSeconds);
      t.maxRssMb = std::max(t.maxRssMb, r.maxRssMb);
    }
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (failed[j] || seconds[j].empty()) continue;
    Timed& t = out[j];
    t.ok = true;
    t.runs = static_cast<int>(seconds[j].size());
    t.seconds = median(seconds[j]);
    t.cpuSeconds = median(cpu[j]);
    t.lastSeconds = seconds[j].back();
    t.minSeconds = *std::min_element(seconds[j].begin(), seconds[j].end());
    t.maxSeconds = *std::max_element(seconds[j].begin(), seconds[j].end());
  }
  return out;
}

/// The string after "key": in a JSON text (the first occurrence), or "".
inline std::string jsonString(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return "";
  const auto open = json.find('"', at + key.size() + 3);
  if (open == std::string::npos) return "";
  const auto close = json.find('"', open + 1);
  return close == std::string::npos ? "" : json.substr(open + 1, close - open - 1);
}

inline std::string fmt(double v, const char* f = "%.2f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace slipguard::bench
