#pragma once
// Helpers of the live-stream tests: free ports on 127.0.0.1, child processes that are always
// killed (RTKLIB str2str casters, the solve), RTCM 3 files cut to N epochs with an RTKLIB time
// tag (so str2str -in file://F::T replays them at their own rate), and a TCP client that
// collects what a server sends.
#include "loopback_sockets.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/time.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace slipguard::test {

/// A port on 127.0.0.1 nothing listens on now (the kernel's choice for port 0).
inline int freeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// `command` (sh -c) in a process group of its own, killed with the group when this goes.
class ChildProcess {
 public:
  explicit ChildProcess(const std::string& command) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ~ChildProcess() { kill(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits at most `seconds` for the exit; its code, or -1 when it is still running.
  int wait(double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (running_) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        running_ = false;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() > until) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return code_;
  }
  void signal(int sig) {
    if (running_) ::kill(-pid_, sig);
  }
  void kill() {
    if (!running_) return;
    ::kill(-pid_, SIGTERM);
    if (wait(2.0) < 0) {
      ::kill(-pid_, SIGKILL);
      wait(5.0);
    }
  }

 private:
  pid_t pid_ = -1;
  bool running_ = true;
  int code_ = -1;
};

/// The first `epochs` epochs of an RTCM 3 file (with the messages before them: 1005, 1019) to
/// `out`, its 1005 repeated every 5 epochs as a reference station sends it (a client that joins
/// late gets the base position), and `out`.tag in RTKLIB's time-tag format (stream.c of 2.4.3: a 64-byte header
/// "TIMETAG RTKLIB 2.4.3" with the start tick, then the start time as uint32 seconds + double
/// fraction, then per write uint32 tick ms, uint32 file position before it), each epoch due at
/// startDelayMs + its time since the first epoch. Returns the epochs written.
inline int writeTaggedRtcm3(const std::string& in, const std::string& out, int epochs, int startDelayMs,
                            const GpsTime& approximate, int skipEpochs = 0) {
  const std::string bytes = readFile(in);
  gnss::Rtcm3Decoder decoder("cut", approximate);
  decoder.completeOnLastMessage(true);
  std::vector<std::pair<double, std::size_t>> ends;  // epoch time since the first, end offset
  std::optional<GpsTime> first;
  std::size_t at = 0;
  std::string written, station;
  // Frame by frame (the 3-byte header gives the length): an epoch ends at the frame completing it.
  while (at + 6 <= bytes.size() && static_cast<int>(ends.size()) < epochs) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data()) + at;
    const std::size_t length = ((p[1] & 0x03) << 8 | p[2]) + 6;
    if ((p[3] << 4 | p[4] >> 4) == 1005) station = bytes.substr(at, length);
    decoder.feed(p, length);
    written += bytes.substr(at, length);
    at += length;
    for (const auto& e : decoder.takeEpochs()) {
      if (skipEpochs > 0) {  // a later stretch: its epochs from the first kept one on
        --skipEpochs;
        written = station;
        continue;
      }
      if (!first) first = e.time;
      ends.emplace_back(e.time - *first, written.size());
      if (ends.size() % 5 == 0) written += station;
    }
  }
  std::ofstream(out, std::ios::binary).write(written.data(), static_cast<std::streamsize>(ends.back().second));
  std::ofstream tag(out + ".tag", std::ios::binary);
  char header[64] = "TIMETAG RTKLIB 2.4.3";
  const std::uint32_t startTick = 0, seconds = static_cast<std::uint32_t>(std::time(nullptr));
  const double fraction = 0.0;
  std::memcpy(header + 60, &startTick, 4);
  tag.write(header, 64);
  tag.write(reinterpret_cast<const char*>(&seconds), 4);
  tag.write(reinterpret_cast<const char*>(&fraction), 8);
  // A record is (tick, file position before the bytes written then): str2str sends, once the
  // tick is due, the bytes up to the next record's position.
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const std::uint32_t tick = static_cast<std::uint32_t>(startDelayMs + std::lround(ends[i].first * 1e3));
    const std::uint32_t position = static_cast<std::uint32_t>(i == 0 ? 0 : ends[i - 1].second);
    tag.write(reinterpret_cast<const char*>(&tick), 4);
    tag.write(reinterpret_cast<const char*>(&position), 4);
  }
  return static_cast<int>(ends.size());
}

/// Waits (at most `seconds`) until something listens on 127.0.0.1:port.
inline bool waitForListener(int port, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool up = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    ::close(fd);
    if (up) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// Connects to 127.0.0.1:port (retrying while it is not up) and collects what comes until the
/// server closes or `seconds` pass; run it on a thread of its own.
inline std::string readTcpUntilClosed(int port, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::string text;
  int fd = -1;
  while (std::chrono::steady_clock::now() < until) {
    fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) break;
    ::close(fd);
    fd = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (fd < 0) return text;
  char buf[4096];
  while (std::chrono::steady_clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

/// Serves `bytes` to the first client of 127.0.0.1:port, then closes; run on a thread.
inline void serveOnce(int listener, const std::string& bytes) {
  const int c = ::accept(listener, nullptr, nullptr);
  if (c < 0) return;
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(c, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  ::close(c);
}


/// `who` (rover / base) of nagoya_static as RTCM 3 (`convert rinex-rtcm3`, in dir/WHO_full.rtcm3)
/// cut and tagged by writeTaggedRtcm3 into `out`; the epochs written.
inline int nagoyaRtcm3(const std::string& nagoya, const std::string& dir, const std::string& who, const std::string& out,
                       int epochs, int startDelayMs, int skipEpochs = 0) {
  const std::string full = dir + "/" + who + "_full.rtcm3";
  if (!std::filesystem::exists(full) &&
      runCommand(std::string(SLIPGUARD_BINARY) + " convert rinex-rtcm3 " + nagoya + "/" + who + ".obs " + nagoya +
                 "/base.nav -o " + full) != 0)
    return 0;
  const GpsTime first = gnss::RinexObsReader(nagoya + "/rover.obs").header().firstObservation;
  return writeTaggedRtcm3(full, out, epochs, startDelayMs, first, skipEpochs);
}

inline bool haveStr2str() { return runCommand("command -v str2str") == 0; }

}  // namespace slipguard::test
