#pragma once
// A one-node Slurm cluster on this machine for the campaign tests: munged, slurmctld and slurmd
// (Debian's munge and slurm-wlm), started directly (no systemd) with a key, a slurm.conf and
// state, spool, log and socket folders written into the test's scratch folder, on free
// localhost ports; stopped again (scontrol shutdown, munged -s, then SIGKILL to the pids it
// started if they outlive a bounded wait) when the object goes.
#include "test_support.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

namespace slipguard::test {

class SlurmTestCluster {
 public:
  /// True when the Slurm and munge programs are on PATH (tools/install-deps.sh installs them).
  static bool installed() {
    return runCommand("(command -v munged && command -v slurmctld && command -v slurmd && command -v sbatch && command -v squeue)") == 0;
  }

  /// Files under a fresh /tmp/sgslurm.XXXXXX (short: munge's socket path must fit sockaddr_un),
  /// removed with the cluster.
  SlurmTestCluster() {
    namespace fs = std::filesystem;
    char tmpl[] = "/tmp/sgslurm.XXXXXX";
    if (!::mkdtemp(tmpl)) {
      problem_ = "cannot create a folder for the cluster";
      return;
    }
    dir_ = tmpl;
    for (const char* sub : {"state", "spool", "log", "munge", "key"}) fs::create_directories(dir_ + "/" + sub);
    ::chmod((dir_ + "/key").c_str(), 0700);
    ::chmod((dir_ + "/munge").c_str(), 0755);
    std::ofstream(dir_ + "/key/munge.key", std::ios::binary) << randomKey();
    ::chmod((dir_ + "/key/munge.key").c_str(), 0400);
    char host[256] = "localhost";
    ::gethostname(host, sizeof host - 1);
    const std::string node = std::string(host).substr(0, std::string(host).find('.'));
    const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
    const int ctldPort = freePort();
    int slurmdPort = freePort();
    while (slurmdPort == ctldPort) slurmdPort = freePort();
    std::ofstream conf(conf_ = dir_ + "/slurm.conf");
    conf << "ClusterName=sgtest\nSlurmctldHost=" << node << "(127.0.0.1)\nSlurmctldPort=" << ctldPort
         << "\nSlurmdPort=" << slurmdPort << "\nSlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
         << "AuthInfo=socket=" << socket() << "\nStateSaveLocation=" << dir_ << "/state\nSlurmdSpoolDir=" << dir_
         << "/spool\nSlurmctldPidFile=" << dir_ << "/slurmctld.pid\nSlurmdPidFile=" << dir_ << "/slurmd.pid\n"
         << "SlurmctldLogFile=" << dir_ << "/log/slurmctld.log\nSlurmdLogFile=" << dir_ << "/log/slurmd.log\n"
         // No cgroups in a container: track processes by parentage, bind nothing.
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n"
         << "AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n"
         << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core_Memory\nReturnToService=2\nKillWait=2\n"
         << "SchedulerType=sched/builtin\nSchedulerParameters=sched_min_interval=0\n"
         << "NodeName=" << node << " NodeAddr=127.0.0.1 CPUs=" << cpus << " RealMemory=4000 State=UNKNOWN\n"
         << "PartitionName=sgtest Nodes=" << node << " Default=YES MaxTime=INFINITE State=UP\n";
    conf.close();
    std::string log;
    if (runCommand("munged -f --socket=" + socket() + " --key-file=" + dir_ + "/key/munge.key --log-file=" + dir_ +
                   "/log/munged.log --pid-file=" + dir_ + "/munge/munged.pid --seed-file=" + dir_ + "/munge/munged.seed", &log) != 0)
      { fail("munged did not start: " + log); return; }
    if (runCommand("slurmctld -f " + conf_ + " -i", &log) != 0) { fail("slurmctld did not start: " + log); return; }
    if (runCommand("slurmd -f " + conf_, &log) != 0) { fail("slurmd did not start: " + log); return; }
    for (int i = 0; i < 300; ++i) {  // up to 60 s for the node to register
      if (runCommand(env() + "sinfo --noheader --format=%T", &log) == 0 && log.rfind("idle", 0) == 0) {
        up_ = true;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    fail("the node did not become idle (sinfo: " + log + ")");
  }

  ~SlurmTestCluster() {
    if (dir_.empty()) return;
    runCommand(env() + "scontrol shutdown");
    runCommand("munged -s --socket=" + socket());
    for (const char* pidFile : {"/slurmctld.pid", "/slurmd.pid", "/munge/munged.pid"}) stopPid(dir_ + pidFile);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  SlurmTestCluster(const SlurmTestCluster&) = delete;
  SlurmTestCluster& operator=(const SlurmTestCluster&) = delete;

  bool up() const { return up_; }
  /// What went wrong starting it, with the daemons' log tails (copied: the folder goes with the cluster).
  const std::string& problem() const { return problem_; }
  /// The environment prefix for commands that talk to this cluster.
  std::string env() const { return "SLURM_CONF=" + conf_ + " "; }
  const std::string& conf() const { return conf_; }

 private:
  std::string socket() const { return dir_ + "/munge/munge.socket"; }

  void fail(const std::string& what) {
    problem_ = what;
    for (const char* log : {"munged.log", "slurmctld.log", "slurmd.log"})
      problem_ += "\n--- " + std::string(log) + ":\n" + readFile(dir_ + "/log/" + log).substr(0, 4000);
  }

  // Waits up to 10 s for the daemon of `pidFile` to end, then kills that pid.
  static void stopPid(const std::string& pidFile) {
    std::ifstream in(pidFile);
    long pid = 0;
    if (!(in >> pid) || pid <= 1) return;
    for (int i = 0; i < 100 && ::kill(static_cast<pid_t>(pid), 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (::kill(static_cast<pid_t>(pid), 0) == 0) ::kill(static_cast<pid_t>(pid), SIGKILL);
  }

  static int freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    int port = 0;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
      port = ntohs(a.sin_port);
    ::close(fd);
    return port;
  }

  static std::string randomKey() {
    std::ifstream in("/dev/urandom", std::ios::binary);
    std::string key(1024, '\0');
    in.read(key.data(), static_cast<std::streamsize>(key.size()));
    return key;
  }

  std::string dir_, conf_, problem_;
  bool up_ = false;
};

}  // namespace slipguard::test
