#include "slipguard/graph/window_run.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/imu_alignment.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/imu_stream.h"
#include "slipguard/graph/solve_outputs.h"
#include "slipguard/graph/window_smoother.h"
#include "slipguard/gnss/observation_stream.h"
#include "slipguard/io/live_output.h"
#include "slipguard/io/solution_export.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/pos_file.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <ostream>
#include <thread>

#include <malloc.h>

namespace slipguard::graph {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = p / 100.0 * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(at));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (at - static_cast<double>(i)) * (v[j] - v[i]);
}

io::JsonObject latencyJson(const std::vector<double>& seconds) {
  io::JsonObject j;
  j.add("median_ms", 1e3 * percentile(seconds, 50))
      .add("p90_ms", 1e3 * percentile(seconds, 90))
      .add("p99_ms", 1e3 * percentile(seconds, 99))
      .add("max_ms", seconds.empty() ? 0.0 : 1e3 * *std::max_element(seconds.begin(), seconds.end()));
  return j;
}

std::vector<std::string> posHeader(const io::SolveConfig& config, const Session& session, const std::string& what) {
  std::vector<std::string> h{"program   : slipguard " SLIPGUARD_VERSION " solve (sliding window, " + what + ")"};
  for (const auto& f : inputFilesOf(config)) h.push_back("inp file  : " + f);
  h.push_back(solutionPointLine(session.roverDeltaHen));
  char buf[96];
  std::snprintf(buf, sizeof buf, "pos mode  : Kinematic (fixed-lag window %.1f s, white-noise acceleration)",
                config.windowSeconds);
  h.push_back(buf);
  h.push_back("freqs     : " + std::to_string(config.frequencies));
  h.push_back("navi sys  : " + config.systems);
  h.push_back("amb res   : LAMBDA wide-lane first per epoch, fix and hold");
  return h;
}

// One status line per epoch: fix, satellites, fixed / carrier DDs, sigmas, ratio, the age of the
// base epoch used and the latency from the epoch's records in to its line out.
void printLive(std::ostream& out, const EpochSolution& e, double age, double latency) {
  const Eigen::Matrix3d c = enuCovariance(e);
  const char* status = e.quality == 1 ? "FIX  " : e.quality == 2 ? "FLOAT" : e.quality == 7 ? "IMU  " : e.quality == 5 ? "SINGLE" : "CODE ";
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s  %s  ns %2d  dd %3d/%3d  sd e/n/u %.3f %.3f %.3f m  ratio %5.1f  age %4.1f s  %6.2f ms\n",
                e.time.toCalendarString(1).c_str(), status, e.satellites, e.fixedDds, e.carrierDds,
                std::sqrt(c(0, 0)), std::sqrt(c(1, 1)), std::sqrt(c(2, 2)), e.ratio, age, 1e3 * latency);
  out << buf << std::flush;
}

// ambiguities.csv with the batch's columns: an arc's reference is its fixed class (the arcs held
// together with it; itself when float). fixed_dd_cycles: N(arc) - N(ref), the integers of the
// holds that join them added up (io/ambiguity_scoring.h says what the integers mean, batch and
// window alike); float_dd_cycles: the values' difference as last solved, where both arcs are
// still in the window (else empty: a marginalised arc's value is no longer differenced in the
// window's current common shift).
void writeWindowArcs(std::ostream& out, const WindowSmoother& smoother) {
  out << "arc,sat,signal,base_signal,first_gpst,last_gpst,epochs,start,ref_arc,float_dd_cycles,sigma_cycles,"
         "fixed_dd_cycles\n";
  const AmbiguityArcs& arcs = smoother.arcs();
  char buf[64];
  for (const auto& arc : arcs) {
    const auto [first, last] = smoother.arcSpan(arc.id);
    const int ref = smoother.fixedClassOf(arc.id);
    const double dd = arc.value - arcs[ref].value;
    if (smoother.inWindow(arc.id) && smoother.inWindow(ref)) std::snprintf(buf, sizeof buf, "%.4f", dd);
    else buf[0] = '\0';
    out << arc.id << ',' << arc.sat.toString() << ',' << arc.code << ',' << arc.baseCode << ',' << first.toString()
        << ',' << last.toString() << ',' << arc.epochs << ',' << toString(arc.start) << ',' << ref << ',';
    // GLONASS FDMA: float only, and no DD in cycles (a wavelength per satellite).
    if (arc.fdma()) out << ",,";
    else out << buf << ",,";
    if (ref != arc.id) out << smoother.heldDifferenceToClass(arc.id);
    out << '\n';
  }
}

// Per stream input (gnss/observation_stream.h): bytes, frames, CRC failures, connections, gaps.
io::JsonObject streamSummary(const SessionReader& reader) {
  io::JsonObject out;
  for (const auto& [role, source] : reader.sources()) {
    const auto* stream = dynamic_cast<const gnss::ObservationStream*>(source);
    if (!stream) continue;
    const gnss::ObservationStreamStats s = stream->stats();
    out.add(role, io::JsonObject()
                      .add("source", stream->name())
                      .add("format", s.format)
                      .add("bytes", s.bytes)
                      .add("frames", s.frames)
                      .add("bad_frames", s.badFrames)
                      .add("epochs", s.epochs)
                      .add("connections", s.connections)
                      .add("connections_lost", s.losses)
                      .add("gaps", s.gaps)
                      .add("longest_gap_s", s.longestGapS));
  }
  if (!out.empty()) out.add("late_base_pairs", reader.lateBasePairs());
  return out;
}

}  // namespace

SolveRunReport runWindowSolve(const io::SolveConfig& config, WarningLog& warnings, const WindowRunOptions& run) {
  const auto start = Clock::now();
  // Every epoch's solve allocates and frees the same few megabytes (Ceres' Jacobians and
  // factorisations); glibc would hand them back to the kernel and fault them in again each time
  // (a third of the epoch's latency). Keep freed memory in the process instead.
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  // output: tcp:// servers listen from the start, so clients can connect while the streams start.
  std::optional<io::LiveOutput> live;
  if (!config.outputs.empty()) live.emplace(config.outputs, config.outputFormat);
  SessionReaderOptions readerOptions;
  readerOptions.continueWithoutBase = true;  // a base that stops: the rover goes on
  readerOptions.realTimeEphemerides = true;  // each epoch with the ephemerides broadcast by then
  // NTRIP casters that want the rover's position: the latest head solution as GGA (the streams'
  // threads read it).
  struct LatestGga {
    std::mutex mutex;
    std::string sentence;
  };
  auto latestGga = std::make_shared<LatestGga>();
  if (config.ggaIntervalS > 0)
    readerOptions.gga = [latestGga] {
      std::lock_guard<std::mutex> lock(latestGga->mutex);
      return latestGga->sentence;
    };
  SessionReader reader(config, warnings, readerOptions);
  // The IMU read as the epochs advance (graph/imu_stream.h); its gaps do not stop the run.
  std::optional<ImuStream> imu;
  if (!config.imu.empty()) imu.emplace(config, warnings);
  const double interval = reader.session().interval > 0 ? reader.session().interval : 1.0;
  WindowOptions options;
  options.smoother = smootherOptions(config, interval);
  if (imu) options.smoother.problem.imu = &imu->session();
  options.windowSeconds = config.windowSeconds;
  options.slipRepair = config.slipRepair;
  std::unique_ptr<WindowSmoother> smoother;
  if (!imu) smoother = std::make_unique<WindowSmoother>(reader.session(), options);

  io::ensureDirectory(config.outputDir);
  const std::filesystem::path dir(config.outputDir);
  std::ofstream headFile((dir / "solution.pos").string());
  if (!headFile) throw Error("cannot write", (dir / "solution.pos").string());
  // solution.pos grows an epoch at a time (the live output): a run that fails after it was
  // opened removes it, so no half-written solution is left (the other files are atomic).
  struct RemoveUnlessKept {
    std::filesystem::path path;
    bool keep = false;
    ~RemoveUnlessKept() {
      std::error_code ignored;
      if (!keep) std::filesystem::remove(path, ignored);
    }
  } headGuard{dir / "solution.pos"};
  io::writePosHeader(headFile, io::PosFormat::LatLonHeight, posHeader(config, reader.session(), "head of the window"));
  io::AtomicFile laggedFile((dir / "solution_lagged.pos").string());
  io::writePosHeader(laggedFile.stream(), io::PosFormat::LatLonHeight,
                     posHeader(config, reader.session(), "each state as it leaves the window"));

  std::vector<double> latency, solveLatency, computeTime;
  EpochCounts head, lagged;
  auto count = [](EpochCounts& c, const EpochSolution& e) {
    (e.quality == 1 ? c.fixed : e.quality == 2 ? c.floating : e.quality == 7 ? c.bridged : c.codeOnly) += 1;
  };
  auto writeLagged = [&](const std::vector<EpochSolution>& states) {
    for (const auto& l : states) {
      io::writePosRecord(laggedFile.stream(), posRecordOf(l, reader.session().roverDeltaHen), io::PosFormat::LatLonHeight);
      count(lagged, l);
    }
  };
  std::optional<GpsTime> lastTime, lastGnss, lastBase;  // of the last state, GNSS epoch, base epoch
  std::size_t single = 0;  // rover epochs after the base ended, beyond the IMU's bridge: SPP (Q 5)
  auto writeHead = [&](const EpochSolution& e, double age, double seconds) {
    io::PosRecord record = posRecordOf(e, reader.session().roverDeltaHen);
    record.age = age;
    io::writePosRecord(headFile, record, io::PosFormat::LatLonHeight);
    headFile.flush();
    if (live) live->write(record);
    if (config.ggaIntervalS > 0) {
      std::ostringstream nmea;
      io::writeNmeaEpoch(nmea, record, nullptr);
      std::lock_guard<std::mutex> lock(latestGga->mutex);
      latestGga->sentence = nmea.str().substr(0, nmea.str().find('\r'));
    }
    latency.push_back(seconds);
    if (run.live) printLive(*run.live, e, age, seconds);
  };
  // One epoch through the window: first, in an IMU session, a state at every missing epoch of a
  // GNSS gap up to max_imu_bridge_s (the IMU alone: Q 7); `readAt` is when its records were read.
  // A rover epoch after the base ended: an IMU-only state while the bridge lasts, else its SPP.
  auto process = [&](const SessionEpoch& epoch, Clock::time_point readAt) {
    if (!epoch.roverOnly) lastBase = epoch.time - epoch.baseAgeSeconds;
    const bool imuBridges = imu && lastTime && imu->session().covers(*lastTime, epoch.time);  // no IMU gap since the last state
    if (epoch.roverOnly && !(imuBridges && lastGnss && epoch.time - *lastGnss <= config.maxImuBridgeSeconds)) {
      EpochSolution e;
      e.time = epoch.time;
      e.position = epoch.sppPosition;
      e.quality = 5;
      e.satellites = epoch.sppSatellites;
      ++single;
      writeHead(e, epoch.baseAgeSeconds, since(readAt));
      return;
    }
    std::vector<SessionEpoch> steps;
    if (imuBridges) {
      const double gap = epoch.time - *lastTime;
      const int missing = static_cast<int>(std::lround(gap / interval)) - 1;
      for (int m = 1; m <= missing && gap <= config.maxImuBridgeSeconds; ++m) {
        SessionEpoch bridge;
        bridge.time = *lastTime + m * interval;
        bridge.imuOnly = true;
        steps.push_back(bridge);
      }
    }
    steps.push_back(epoch);
    if (epoch.roverOnly) steps.back().imuOnly = true;
    for (const auto& step : steps) {
      const auto t1 = Clock::now();
      const EpochSolution e = smoother->add(step);
      solveLatency.push_back(since(t1));
      const Clock::time_point start = step.time == epoch.time ? readAt : t1;
      writeHead(e, lastBase ? step.time - *lastBase : 0.0, since(start));
      count(head, e);
      smoother->marginalizeLeaving();  // after the answer is out: not in its latency
      computeTime.push_back(since(start));
      writeLagged(smoother->takeLagged());
    }
    lastTime = epoch.time;
    if (!epoch.roverOnly) lastGnss = epoch.time;
  };

  // An IMU session starts once the IMU is aligned (graph/imu_alignment.h: the heading needs the
  // vehicle to move): the epochs until then are kept and go through the window at that moment.
  std::vector<SessionEpoch> waiting;
  double alignmentWaitS = 0;
  auto tryAlign = [&]() {
    Session s = reader.session();
    s.epochs = waiting;
    const double span = s.epochs.back().time - s.epochs.front().time;
    ImuAlignment a;
    try {
      a = alignImu(imu->session(), s, options.smoother.problem.alignment);
    } catch (const Error&) {
      return false;  // too few epochs with a velocity yet
    }
    if (!a.headingObserved && span < options.smoother.problem.alignment.maxWindowS) return false;
    options.initialAttitude = a.attitude.front();
    options.initialBias = a.bias;
    smoother = std::make_unique<WindowSmoother>(reader.session(), options);
    alignmentWaitS = span;
    for (const auto& e : waiting) process(e, Clock::now());  // latency without the wait
    waiting.clear();
    return true;
  };

  std::optional<GpsTime> firstTime;
  double imuStreamSeconds = 0;
  const auto wallStart = Clock::now();
  SessionEpoch epoch;
  for (;;) {
    const auto t0 = Clock::now();
    if (!reader.next(epoch)) break;
    if (run.realtime) {  // the epoch is "in" at its own time after the first
      if (!firstTime) firstTime = epoch.time;
      const auto due = wallStart + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(epoch.time - *firstTime));
      std::this_thread::sleep_until(due);
    }
    // The IMU read and fused up to just past the epoch. Its rows come in between the GNSS epochs
    // (100 Hz), so that work is not the epoch's latency: timed apart (timings.imu_stream_s).
    const auto imuStart = Clock::now();
    if (imu) imu->advanceTo(epoch.time);
    const auto imuSpent = Clock::now() - imuStart;
    imuStreamSeconds += std::chrono::duration<double>(imuSpent).count();
    // A live stream's epoch is "in" when its last byte (of rover and base) arrived.
    const auto arrival = reader.lastArrival();
    const auto readAt = arrival ? *arrival + imuSpent : run.realtime ? Clock::now() - imuSpent : t0 + imuSpent;
    if (imu && !imu->inside(epoch.time)) {
      warnings.warn(kWarnOutsideImuSpan, "GNSS epoch " + epoch.time.toString(1) + " is outside the IMU log's span " +
                                             imu->first().toString(1) + " to " +
                                             (imu->ended() ? imu->last().toString(1) : std::string("...")) + ": not solved");
      continue;
    }
    if (!smoother) {
      waiting.push_back(epoch);
      tryAlign();
    } else {
      process(epoch, readAt);
    }
    // Keep the IMU from the oldest state on (from the first epoch waiting for the alignment).
    if (imu && !waiting.empty()) imu->release(waiting.front().time);
    if (imu && smoother && smoother->oldestStateTime()) imu->release(*smoother->oldestStateTime());
  }
  const Session& session = reader.finish();
  if (!smoother && !waiting.empty()) {  // the session ended before the heading was seen: align on all of it
    options.smoother.problem.alignment.maxWindowS = 0;
    tryAlign();
  }
  if (!smoother) throw Error("the IMU log overlaps fewer than two GNSS epochs with a velocity", config.imu);
  writeLagged(smoother->finish());
  headFile.close();
  const WindowSmoother& window = *smoother;

  SlipStageResult slipTable;
  std::size_t repaired = 0, rejected = 0, repairedWithinTwo = 0;
  std::vector<double> repairLatency;  // of the repaired slips (a rejected one is no slip)
  for (const auto& s : window.slips()) {
    slipTable.decisions.push_back(s.decision);
    rejected += s.decision.status == "rejected";
    if (s.decision.status != "repaired") continue;
    ++repaired;
    repairedWithinTwo += s.repairLatencyEpochs <= 2;
    repairLatency.push_back(s.repairLatencyEpochs);
  }
  io::AtomicFile slipsFile((dir / "slips.csv").string()), summaryFile((dir / "summary.json").string()),
      arcsFile((dir / "ambiguities.csv").string());
  writeSlipsCsv(slipsFile.stream(), slipTable);
  writeWindowArcs(arcsFile.stream(), window);

  const WindowStatistics& st = window.statistics();
  const std::size_t epochs = latency.size();
  // Fix rates over the GNSS epochs (bridged IMU-only states excluded, as in batch mode).
  auto rate = [single](const EpochCounts& c, std::size_t n) {
    const std::size_t gnss = c.fixed + c.floating + c.codeOnly + single;
    return gnss ? static_cast<double>(n) / gnss : 0.0;
  };
  io::JsonObject bands, warningCounts, preScreens;
  for (const auto& [system, list] : session.bands) bands.add(std::string(1, system), std::string(list.begin(), list.end()));
  for (const auto& [k, v] : warnings.counts()) warningCounts.add(k, v);
  for (const auto& [k, v] : session.preScreenFlags) preScreens.add(k, v);
  io::JsonObject j;
  j.add("mode", "window")
      .add("window_s", config.windowSeconds)
      .add("epochs", epochs)
      .add("base_position", basePositionSummary(session))
      .add("solution_point", solutionPointSummary(session))
      .add("rover_epochs", session.roverEpochs)
      .add("paired_epochs", session.pairedEpochs)
      .add("epochs_without_dd", session.epochsWithoutDd)
      .add("fixed_epochs", head.fixed)
      .add("float_epochs", head.floating)
      .add("code_only_epochs", head.codeOnly)
      .add("imu_bridged_epochs", head.bridged)
      .add("single_epochs_after_base_ended", single)
      .add("rover_only_epochs", session.roverOnlyEpochs)
      .add("satellite_epochs_awaiting_ephemeris", session.awaitingEphemeris)
      .add("fix_rate", rate(head, head.fixed))
      .add("lagged", io::JsonObject()
                         .add("fixed_epochs", lagged.fixed)
                         .add("float_epochs", lagged.floating)
                         .add("code_only_epochs", lagged.codeOnly)
                         .add("imu_bridged_epochs", lagged.bridged)
                         .add("fix_rate", rate(lagged, lagged.fixed)))
      .add("latency", latencyJson(latency).add("solve_median_ms", 1e3 * percentile(solveLatency, 50))
                                              .add("solve_p99_ms", 1e3 * percentile(solveLatency, 99))
                                              // with the marginalisation after the answer: the
                                              // epoch's whole compute, the bound on the input rate
                                              .add("compute_median_ms", 1e3 * percentile(computeTime, 50))
                                              .add("compute_p99_ms", 1e3 * percentile(computeTime, 99))
                                              .add("realtime", run.realtime)
                                              .add("imu_alignment_wait_s", alignmentWaitS))
      .add("systems", config.systems)
      .add("frequencies", config.frequencies)
      .add("bands", bands)
      .add("pre_screen_flags", preScreens)
      .add("window", io::JsonObject()
                         .add("marginalized_states", st.marginalized)
                         .add("arcs", st.arcs)
                         .add("holds", st.holds)
                         .add("holds_taken_back", st.holdsTakenBack)
                         .add("holds_released", st.holdsReleased)
                         .add("fixing_attempts", st.fixingAttempts)
                         .add("fixing_validated", st.fixingValidated)
                         .add("solves", st.solves)
                         .add("solver_iterations", st.solverIterations)
                         .add("levenberg_marquardt_solves", st.ceresSolves)
                         .add("imu_gaps", imu ? imu->gaps() : 0)
                         .add("imu_gap_states", st.imuGapStates)
                         .add("solves_not_converged", st.solvesNotConverged)
                         .add("covariance_failures", st.covarianceFailures)
                         .add("max_prior_rows", st.maxPriorRows))
      .add("outliers_down_weighted", st.outliersDownWeighted)
      .add("slips", io::JsonObject()
                        .add("enabled", config.slipRepair)
                        .add("decisions", slipTable.decisions.size())
                        .add("repaired", repaired)
                        .add("rejected", rejected)
                        .add("new_arcs", slipTable.decisions.size() - repaired - rejected)
                        .add("repaired_within_2_epochs", repairedWithinTwo)
                        .add("repair_latency_epochs_median", percentile(repairLatency, 50))
                        .add("repair_latency_epochs_max", repairLatency.empty() ? 0.0 : *std::max_element(repairLatency.begin(), repairLatency.end())))
      .add("timings", io::JsonObject()
                          .add("build_s", st.buildSeconds)
                          .add("solve_s", st.solveSeconds)
                          .add("linearize_s", st.linearizeSeconds)
                          .add("marginalize_s", st.marginalizeSeconds)
                          .add("imu_stream_s", imuStreamSeconds)
                          .add("total_s", since(start)))
      .add("warnings", warningCounts);
  if (!config.antex.empty()) j.add("antennas", antennaSummary(session, config));
  if (const io::JsonObject streams = streamSummary(reader); !streams.empty()) j.add("streams", streams);
  summaryFile.stream() << j.str() << "\n";
  headGuard.keep = true;
  laggedFile.commit();
  arcsFile.commit();
  slipsFile.commit();
  summaryFile.commit();

  SolveRunReport report;
  report.epochs = epochs;
  report.bridgedEpochs = head.bridged;
  report.fixedEpochs = head.fixed;
  report.floatEpochs = head.floating;
  report.codeOnlyEpochs = head.codeOnly;
  report.arcs = st.arcs;
  report.fixedAmbiguities = st.holds;
  report.converged = st.solvesNotConverged == 0;
  report.unsettledSolves = st.solvesNotConverged;
  report.totalSeconds = since(start);
  return report;
}

}  // namespace slipguard::graph
