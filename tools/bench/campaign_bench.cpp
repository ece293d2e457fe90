// The campaign's local pool (issue 25, part 2): `slipguard campaign -j 2` against `-j 1` (one
// solve at a time) on the same 8-session campaign: the four short real sessions of ../shared/data
// (nagoya_static, geonet_0759_3040, sept_3034, cssrlib_078) and data/sim_static.yaml (10 min) and
// data/sim_drive.yaml (5 min), each GNSS-only and with the simulated 4-IMU cluster. Each run
// starts from an empty campaign folder, without the summary's PNG (a serial step after the pool);
// the two are interleaved so load from other work on the machine falls on both alike. Reports
// the median wall and CPU time of each, the speed-up (target: >= 1.7 on 2 cores) and the load
// average before and after and what two busy loops get against one, since the machine may be
// shared.
// Usage: campaign_bench [--repeats N (3)] [--jobs J (2)] [--work DIR]
// Environment: SLIPGUARD_SHARED_DATA, SLIPGUARD_BIN as for solve_bench.
#include "bench_process.h"
#include "solve_bench_inputs.h"

#include <cstdio>
#include <cstring>
#include <ctime>
#include <thread>
#include <string>

namespace {

using namespace slipguard::bench;

std::string loadAverage() {
  std::string s = readText("/proc/loadavg");
  return s.substr(0, s.find(' ', s.find(' ', s.find(' ') + 1) + 1));  // 1, 5 and 15 min
}

std::string manifest(const std::string& d, const fs::path& work) {
  auto sim = [&](const std::string& name, const std::string& folder, bool imu) {
    const std::string f = (work / folder).string();
    return "  - {name: " + name + ", rover: " + f + "/rover.obs, base: " + f + "/base.obs, nav: " + f +
           "/brdc.nav, base_position: header, systems: [G, E, C], truth: " + f + "/truth.csv" +
           (imu ? ", imu: " + f + "/imu.csv, cluster: " + f + "/cluster.yaml" : "") + "}\n";
  };
  return "sessions:\n"
         "  - {name: nagoya, rover: " + d + "/nagoya_static/rover.obs, base: " + d + "/nagoya_static/base.obs, nav: [" + d +
         "/nagoya_static/base.nav], base_position_llh: [35.134707705, 136.977577939, 104.853]}\n"
         "  - {name: geonet, rover: " + d + "/geonet_0759_3040/07590920.05o, base: " + d + "/geonet_0759_3040/30400920.05o, nav: [" +
         d + "/geonet_0759_3040/07590920.05n], base_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667], systems: [G]}\n"
         "  - {name: sept, rover: " + d + "/sept_3034/SEPT265G.21O, base: " + d + "/sept_3034/3034265G.21O, nav: [" + d +
         "/sept_3034/SEPT2650.21P], base_position_ecef: [-3959400.631, 3385704.533, 3667523.111], systems: [G, E, J]}\n"
         "  - {name: cssrlib, rover: " + d + "/cssrlib_078/SEPT078M.21O, base: " + d + "/cssrlib_078/3034078M1.21O, nav: [" + d +
         "/cssrlib_078/SEPT078M.21P], base_position_ecef: [-3959400.631, 3385704.533, 3667523.111]}\n" +
         sim("static", "sim_static", false) + sim("static_imu", "sim_static", true) + sim("drive", "sim_drive", false) +
         sim("drive_imu", "sim_drive", true);
}

// CPU seconds that `threads` busy loops get in `seconds` of wall time: how much of the machine
// this bench can have right now (2 cores idle: 2 loops get twice what 1 gets).
double busyLoopCpu(int threads, double seconds) {
  timespec a{}, b{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &a);
  std::vector<std::thread> loops;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (int i = 0; i < threads; ++i)
    loops.emplace_back([end] {
      volatile unsigned long n = 0;
      while (std::chrono::steady_clock::now() < end) n = n + 1;
    });
  for (auto& t : loops) t.join();
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &b);
  return (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3, jobs = 2;
  std::string workArg;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--jobs") && i + 1 < argc) jobs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--work") && i + 1 < argc) workArg = argv[++i];
    else {
      std::fprintf(stderr, "usage: campaign_bench [--repeats N] [--jobs J] [--work DIR]\n");
      return 1;
    }
  }
  const auto env = benchEnvironment("campaign_bench", SLIPGUARD_BINARY, SLIPGUARD_SHARED_DATA_DIR, workArg);
  if (!env) return 1;
  for (const char* folder : {"nagoya_static", "geonet_0759_3040", "sept_3034", "cssrlib_078"})
    if (!fs::exists(fs::path(env->data) / folder)) {
      std::printf("SKIP: shared data %s not found under %s\n", folder, env->data.c_str());
      return 0;
    }
  for (const char* sim : {"sim_static", "sim_drive"}) {
    const fs::path out = env->work / sim;
    if (fs::exists(out / "truth.csv")) continue;
    const RunResult r = runChild({env->slipguard, "simulate", std::string(SLIPGUARD_SOURCE_DIR) + "/data/" + sim + ".yaml", "-o",
                                  out.string()}, (env->work / (std::string(sim) + ".log")).string(), 600);
    if (!r.ok) {
      std::fprintf(stderr, "campaign_bench: simulate %s failed:\n%s\n", sim, tail(r.log).c_str());
      return 1;
    }
  }
  const fs::path m = env->work / "campaign.yaml";
  std::ofstream(m) << manifest(env->data, env->work);

  auto run = [&](int j) {
    return [&, j](int rep) {
      const fs::path dir = env->work / ("j" + std::to_string(j) + "_" + std::to_string(rep));
      fs::remove_all(dir);
      return runChild({env->slipguard, "campaign", m.string(), "-o", dir.string(), "-j", std::to_string(j), "--no-plot"},
                      dir.string() + ".log", 1800);
    };
  };
  std::printf("  load average (1, 5, 15 min) before: %s; %ld CPUs online\n", loadAverage().c_str(), sysconf(_SC_NPROCESSORS_ONLN));
  const double one = busyLoopCpu(1, 2.0), two = busyLoopCpu(2, 2.0);
  std::printf("  busy loops for 2 s: 1 thread got %.2f s CPU, 2 threads %.2f s (%.2fx: the parallelism to be had now)\n", one,
              two, two / one);
  const std::vector<Timed> t = timeInterleaved(repeats, {run(1), run(jobs)});
  std::printf("  load average after: %s\n", loadAverage().c_str());
  if (!t[0].ok || !t[1].ok) {
    std::fprintf(stderr, "campaign_bench: a campaign failed: %s %s\n", t[0].error.c_str(), t[1].error.c_str());
    return 1;
  }
  std::printf("  8 sessions, %d runs each (median, min-max):\n", repeats);
  // CPU / wall: the cores the campaign had on average (one process alone on an idle machine: ~1;
  // well below 1 for -j 1 means other work took the cores, and then -j 2 cannot gain).
  std::printf("    -j 1:  %.2f s (%.2f-%.2f) wall, %.2f s CPU, CPU/wall %.2f\n", t[0].seconds, t[0].minSeconds,
              t[0].maxSeconds, t[0].cpuSeconds, t[0].cpuSeconds / t[0].seconds);
  std::printf("    -j %d:  %.2f s (%.2f-%.2f) wall, %.2f s CPU, CPU/wall %.2f\n", jobs, t[1].seconds, t[1].minSeconds,
              t[1].maxSeconds, t[1].cpuSeconds, t[1].cpuSeconds / t[1].seconds);
  std::printf("  speed-up -j %d / -j 1: %.2fx (issue 25 asks >= 1.7x on 2 idle cores)\n", jobs, t[0].seconds / t[1].seconds);
  return 0;
}
