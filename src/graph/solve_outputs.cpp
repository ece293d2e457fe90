#include "slipguard/graph/solve_outputs.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/graph/session_antennas.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/stream_uri.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace slipguard::graph {
namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// Appends v as printf's %.<precision>g or %.<precision>f would (std::to_chars is specified to
// give the same characters): residuals.csv has a row per factor, where snprintf was a twentieth
// of the solve.
void appendNumber(std::string& line, double v, std::chars_format format, int precision) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v, format, precision).ptr;
  line.append(buf, end);
}

}  // namespace

Eigen::Matrix3d enuCovariance(const EpochSolution& e) {
  const Geodetic g = ecefToGeodetic(e.position);
  const Eigen::Matrix3d R = rotationEcefToEnu(g.lat, g.lon);
  return R * e.positionCovariance * R.transpose();
}

io::PosRecord posRecordOf(const EpochSolution& e, const Eigen::Vector3d& roverDeltaHen) {
  io::PosRecord r;
  r.time = e.time;
  r.ecef = markerOf(e.position, roverDeltaHen);
  r.quality = e.quality;
  r.satellites = e.satellites;
  io::setPosCovariance(r, enuCovariance(e));
  r.ratio = e.quality == 1 ? e.ratio : 0.0;
  return r;
}

std::string solutionPointLine(const Eigen::Vector3d& roverDeltaHen) {
  if (roverDeltaHen.isZero()) return "pos point : the rover's antenna reference point (ARP; its DELTA H/E/N is 0)";
  char buf[128];
  std::snprintf(buf, sizeof buf, "pos point : the rover's marker = ARP - ANTENNA: DELTA H/E/N %.4f %.4f %.4f m",
                roverDeltaHen[0], roverDeltaHen[1], roverDeltaHen[2]);
  return buf;
}

io::JsonObject solutionPointSummary(const Session& session) {
  auto hen = [](const Eigen::Vector3d& d) {
    io::JsonObject j;
    j.add("h", d[0]).add("e", d[1]).add("n", d[2]);
    return j;
  };
  io::JsonObject j;
  j.add("point", session.roverDeltaHen.isZero() ? "arp" : "marker")
      .add("rover_delta_hen_m", hen(session.roverDeltaHen))
      .add("base_delta_hen_m", hen(session.baseDeltaHen));
  return j;
}

std::vector<std::string> solutionPosHeader(bool imu, const io::SolveConfig& config, const Eigen::Vector3d& roverDeltaHen) {
  std::vector<std::string> header{"program   : slipguard " SLIPGUARD_VERSION " solve (batch factor-graph smoother)"};
  for (const auto& f : inputFilesOf(config)) header.push_back("inp file  : " + f);
  header.push_back(solutionPointLine(roverDeltaHen));
  header.push_back(imu ? "pos mode  : Kinematic (batch smoother, preintegrated IMU factors)"
                       : "pos mode  : Kinematic (batch smoother, white-noise acceleration)");
  header.push_back("freqs     : " + std::to_string(config.frequencies));
  header.push_back("elev mask : " + fmt("%.1f deg", config.elevationMaskDeg));
  header.push_back("navi sys  : " + config.systems);
  header.push_back("amb res   : LAMBDA wide-lane first, ratio " + fmt("%.1f", config.ratioThreshold) +
                   ", success rate " + fmt("%.4f", config.minSuccessRate) + ", partial, hold");
  return header;
}

void writeSolutionPos(std::ostream& out, const SmootherResult& result, const io::SolveConfig& config,
                      const Eigen::Vector3d& roverDeltaHen) {
  io::writePosHeader(out, io::PosFormat::LatLonHeight, solutionPosHeader(result.imu, config, roverDeltaHen));
  for (const auto& e : result.epochs) io::writePosRecord(out, posRecordOf(e, roverDeltaHen), io::PosFormat::LatLonHeight);
}

void writeStatesHeader(std::ostream& out, bool imu) {
  out << "gpst,x,y,z,vx,vy,vz,sdx,sdy,sdz,q,ns,carrier_dd,fixed_dd";
  if (imu)
    out << ",qw,qx,qy,qz,roll_deg,pitch_deg,heading_deg,bgx,bgy,bgz,bax,bay,baz,"
           "sd_tilt_e_deg,sd_tilt_n_deg,sd_heading_deg,sd_bgx,sd_bgy,sd_bgz,sd_bax,sd_bay,sd_baz";
  out << '\n';
}

void writeStatesRow(std::ostream& out, const EpochSolution& e, bool imu) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%d,%d",
                e.time.toString().c_str(), e.position.x(), e.position.y(), e.position.z(), e.velocity.x(),
                e.velocity.y(), e.velocity.z(), std::sqrt(e.positionCovariance(0, 0)),
                std::sqrt(e.positionCovariance(1, 1)), std::sqrt(e.positionCovariance(2, 2)), e.quality, e.satellites,
                e.carrierDds, e.fixedDds);
  out << buf;
  if (imu) {
    const Geodetic g = ecefToGeodetic(e.position);
    const LevelAttitude a = levelAttitude(e.attitude.toRotationMatrix(), g.lat, g.lon);
    std::snprintf(buf, sizeof buf, ",%.9f,%.9f,%.9f,%.9f,%.4f,%.4f,%.4f,%.4e,%.4e,%.4e,%.4e,%.4e,%.4e", e.attitude.w(),
                  e.attitude.x(), e.attitude.y(), e.attitude.z(), a.roll * constants::kRadToDeg,
                  a.pitch * constants::kRadToDeg, a.heading * constants::kRadToDeg, e.bias[0], e.bias[1], e.bias[2],
                  e.bias[3], e.bias[4], e.bias[5]);
    out << buf;
    // Attitude sigmas as rotations about the local east, north and up axes (deg).
    const Eigen::Matrix3d R = rotationEcefToEnu(g.lat, g.lon);
    const Eigen::Vector3d sdAttitude = (R * e.attitudeCovariance * R.transpose()).diagonal().cwiseSqrt();
    const Eigen::Matrix<double, 6, 1> sdBias = e.biasCovariance.diagonal().cwiseSqrt();
    std::snprintf(buf, sizeof buf, ",%.4f,%.4f,%.4f,%.3e,%.3e,%.3e,%.3e,%.3e,%.3e", sdAttitude[0] * constants::kRadToDeg,
                  sdAttitude[1] * constants::kRadToDeg, sdAttitude[2] * constants::kRadToDeg, sdBias[0], sdBias[1],
                  sdBias[2], sdBias[3], sdBias[4], sdBias[5]);
    out << buf;
  }
  out << '\n';
}

void writeStatesCsv(std::ostream& out, const SmootherResult& result) {
  writeStatesHeader(out, result.imu);
  for (const auto& e : result.epochs) writeStatesRow(out, e, result.imu);
}

void writeAtmosphereCsv(std::ostream& out, const SessionProblem& problem) {
  // One row per epoch and state: the SD slant ionosphere of a satellite (m of L1 group delay,
  // rover - base) or, with sat "ZWD", the relative zenith wet delay (m, rover - base).
  out << "gpst,sat,value_m\n";
  const AtmosphereStates& a = problem.atmosphere();
  char buf[32];
  for (std::size_t k = 0; k < problem.states().size(); ++k) {
    const std::string t = problem.states()[k].time.toString();
    for (const auto& [sat, value] : a.ionosphereAt(static_cast<int>(k))) {
      std::snprintf(buf, sizeof buf, "%.4f", value);
      out << t << ',' << sat.toString() << ',' << buf << '\n';
    }
    if (const double* z = a.wetZenith(static_cast<int>(k))) {
      std::snprintf(buf, sizeof buf, "%.4f", *z);
      out << t << ",ZWD," << buf << '\n';
    }
  }
}

void writeResidualsHeader(std::ostream& out) {
  out << "gpst,factor,sat,ref_sat,signal,residual,sigma,normalized,robust_weight,arc\n";
}

void writeResidualRows(std::ostream& out, const SessionProblem& problem, const ResidualSpan& span) {
  const auto& states = problem.states();
  const int end = span.endEpoch < 0 ? static_cast<int>(states.size()) : span.endEpoch;
  std::vector<std::string> times(states.size());  // formatted once per epoch, not once per factor
  for (int k = std::max(span.firstEpoch, 0); k < end; ++k) times[static_cast<std::size_t>(k)] = states[static_cast<std::size_t>(k)].time.toString();
  std::string numbers;
  for (const auto& f : problem.factors()) {
    if (f.epoch < span.firstEpoch || f.epoch >= end) continue;
    const FactorResidual r = problem.evaluate(f);
    const bool pair = f.kind == FactorKind::Code || f.kind == FactorKind::Carrier || f.kind == FactorKind::Doppler ||
                      f.kind == FactorKind::AmbiguityHold;
    const bool single = f.kind == FactorKind::AmbiguityPrior || (f.kind == FactorKind::Atmosphere && f.sat.prn != 0);
    out << times[static_cast<std::size_t>(f.epoch)] << ',' << toString(f.kind) << ','
        << (pair || single ? f.sat.toString() : "") << ',' << (pair ? f.ref.toString() : "") << ',' << f.signal;
    numbers.clear();
    for (const double v : {r.residual, f.sigma}) numbers += ',', appendNumber(numbers, v, std::chars_format::general, 6);
    for (const double v : {r.normalized, r.weight}) numbers += ',', appendNumber(numbers, v, std::chars_format::fixed, 4);
    numbers += ',';
    out << numbers;
    if (f.arc >= 0) out << (span.arcIds ? (*span.arcIds)[static_cast<std::size_t>(f.arc)] : f.arc);
    out << '\n';
  }
}

void writeResidualsCsv(std::ostream& out, const SessionProblem& problem) {
  writeResidualsHeader(out);
  writeResidualRows(out, problem, {});
}

void writeSlipsHeader(std::ostream& out) {
  // DESIGN.md's columns, then the jump's sigma (the float jump alone does not say how sure it is)
  // and a note: common_shift (the repair set a tunnel cluster's common shift, graph/arc_jumps.h)
  // or half_cycle (the new arc stays float).
  out << "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status,jump_sigma_cycles,"
         "note\n";
}

void writeSlipRow(std::ostream& out, const SlipDecisionRecord& d) {
  char buf[160];
  out << d.time.toString() << ',' << d.sat.toString() << ',' << d.signal << ',' << d.detector << ',';
  std::snprintf(buf, sizeof buf, "%.4g,%.4g,", d.statistic, d.threshold);
  out << buf;
  if (std::isfinite(d.floatJumpCycles)) out << fmt("%.4f", d.floatJumpCycles);
  out << ',';
  if (d.repairedCycles) out << *d.repairedCycles;
  out << ',' << d.status << ',';
  if (std::isfinite(d.jumpSigmaCycles)) out << fmt("%.4f", d.jumpSigmaCycles);
  out << ',' << d.note << '\n';
}

void writeSlipsCsv(std::ostream& out, const SlipStageResult& slips) {
  writeSlipsHeader(out);
  for (const auto& d : slips.decisions) writeSlipRow(out, d);
}

void writeAmbiguitiesCsv(std::ostream& out, const SessionProblem& problem, const AmbiguityFixing& fixing) {
  out << "arc,sat,signal,base_signal,first_gpst,last_gpst,epochs,start,ref_arc,float_dd_cycles,sigma_cycles,"
         "fixed_dd_cycles\n";
  std::map<int, const DdAmbiguity*> ddOf;
  for (const auto& dd : fixing.dds) ddOf[dd.arc] = &dd;
  const auto& states = problem.states();
  char buf[160];
  for (const auto& arc : problem.arcs()) {
    out << arc.id << ',' << arc.sat.toString() << ',' << arc.code << ',' << arc.baseCode << ','
        << states[static_cast<std::size_t>(arc.firstEpoch)].time.toString() << ','
        << states[static_cast<std::size_t>(arc.lastEpoch)].time.toString() << ',' << arc.epochs << ','
        << toString(arc.start) << ',';
    const int ref = fixing.refOf.empty() ? arc.id : fixing.refOf[static_cast<std::size_t>(arc.id)];
    out << ref << ',';
    const auto it = ddOf.find(arc.id);
    if (arc.fdma()) {
      out << ",,";  // GLONASS FDMA: float only, and no DD in cycles (a wavelength per satellite)
    } else if (it != ddOf.end()) {
      std::snprintf(buf, sizeof buf, "%.4f,%.4f,", it->second->floatValue, it->second->sigma);
      out << buf;
      if (it->second->fixed) out << static_cast<long long>(*it->second->fixed);
    } else {
      out << "0,0,";  // the reference of its component
      if (fixing.fixedArcs.count(arc.id)) out << 0;
    }
    out << '\n';
  }
}

std::vector<std::string> inputFilesOf(const io::SolveConfig& config) {
  std::vector<std::string> files;
  // A stream's URI as printed: an NTRIP password masked.
  const auto add = [&](const std::string& f) { files.push_back(io::isStreamUri(f) ? io::parseStreamUri(f).text : f); };
  for (const auto& f : config.roverPaths()) add(f);
  for (const auto& f : config.basePaths()) add(f);
  for (const auto& f : config.nav) files.push_back(f);
  return files;
}

io::JsonObject& addSessionCounts(io::JsonObject& j, const Session& session, const io::JsonObject& preScreens,
                                 const EpochCounts& counts) {
  return j.add("base_position", basePositionSummary(session))
      .add("solution_point", solutionPointSummary(session))
      .add("rover_epochs", session.roverEpochs)
      .add("paired_epochs", session.pairedEpochs)
      .add("epochs_without_dd", session.epochsWithoutDd)
      .add("pre_screen_flags", preScreens)
      .add("fixed_epochs", counts.fixed)
      .add("float_epochs", counts.floating)
      .add("code_only_epochs", counts.codeOnly)
      .add("imu_bridged_epochs", counts.bridged);
}

io::JsonObject basePositionSummary(const Session& session) {
  io::JsonObject j;
  j.add("source", session.basePositionSource)
      .add("x", session.basePosition.x())
      .add("y", session.basePosition.y())
      .add("z", session.basePosition.z())
      .add("spp_epochs", session.baseSppEpochs)
      .add("interpolated_base_epochs", session.interpolatedBaseEpochs);
  if (session.baseSppEpochs > 0) j.add("spp_offset_m", session.baseSppOffsetM);
  return j;
}

io::JsonObject antennaSummary(const Session& session, const io::SolveConfig& config) {
  io::JsonObject j;
  j.add("antex", config.antex)
      .add("rover", session.roverAntenna)
      .add("rover_used", session.roverAntennaUsed)
      .add("base", session.baseAntenna)
      .add("base_used", session.baseAntennaUsed);
  return j;
}

io::JsonObject solveSummary(const Session& session, const SessionProblem& problem, const SmootherResult& result,
                            const io::SolveConfig& config, const SolveTimings& timings, const WarningLog& warnings) {
  const EpochCounts counts = countEpochs(result.epochs);
  std::map<std::string, std::size_t> factorCounts, arcStarts;
  for (const auto& f : problem.factors()) ++factorCounts[toString(f.kind)];
  for (const auto& a : problem.arcs()) ++arcStarts[toString(a.start)];
  io::JsonObject factors, starts, bands, warningCounts, timing, fixing, preScreens;
  for (const auto& [k, v] : session.preScreenFlags) preScreens.add(k, v);
  for (const auto& [k, v] : factorCounts) factors.add(k, v);
  for (const auto& [k, v] : arcStarts) starts.add(k, v);
  for (const auto& [system, list] : session.bands) bands.add(std::string(1, system), std::string(list.begin(), list.end()));
  for (const auto& [k, v] : warnings.counts()) warningCounts.add(k, v);
  std::size_t fixedDds = 0;
  for (const auto& dd : result.fixing.dds) fixedDds += dd.fixed.has_value();
  fixing.add("dd_ambiguities", result.fixing.dds.size())
      .add("fixed", fixedDds)
      .add("wide_lanes_fixed", result.fixing.wideLanesFixed)
      .add("decision_blocks", result.fixing.decisionBlocks)
      .add("ratio", result.fixing.ratio)
      .add("success_rate", result.fixing.successRate)
      .add("validated", result.fixing.fixed)
      .add("failing_float_integer_test", result.fixing.failingModelTest)
      .add("released_by_hold_check", result.holds.released)
      .add("reason", result.fixing.reason);
  std::vector<io::JsonObject> stages;
  for (const auto& s : result.stages)
    stages.push_back(io::JsonObject()
                         .add("stage", s.name)
                         .add("iterations", s.iterations)
                         .add("converged", s.converged)
                         .add("initial_cost", s.initialCost)
                         .add("final_cost", s.finalCost)
                         .add("seconds", s.seconds)
                         .add("message", s.message));
  timing.add("read_s", timings.readSeconds)
      .add("build_s", timings.buildSeconds)
      .add("solve_s", timings.solveSeconds)
      .add("fixing_s", result.fixing.seconds)
      .add("covariance_s", result.covarianceSeconds)
      .add("total_s", timings.totalSeconds);
  io::JsonObject j;
  j.add("mode", config.mode)
      .add("epochs", result.epochs.size());
  addSessionCounts(j, session, preScreens, counts)
      .add("fix_rate", result.epochs.size() == counts.bridged
                           ? 0.0
                           : static_cast<double>(counts.fixed) / (result.epochs.size() - counts.bridged))
      .add("converged", result.converged)
      .add("covariance_computed", result.covarianceComputed)
      .add("systems", config.systems)
      .add("frequencies", config.frequencies)
      .add("bands", bands)
      .add("factors", factors)
      .add("arcs", problem.arcs().size())
      .add("arc_starts", starts)
      .add("ambiguity_resolution", fixing)
      .add("outliers_down_weighted", result.outliersDownWeighted)
      .add("slips", io::JsonObject()
                        .add("enabled", config.slipRepair)
                        .add("decisions", result.slips.decisions.size())
                        .add("repaired", result.slips.repaired)
                        .add("new_arcs", result.slips.newArcs)
                        .add("rejected", result.slips.rejected)
                        .add("detection_rounds", result.slips.rounds)
                        .add("rebuilds", result.slips.rebuilds)
                        .add("jumps_tested", result.slips.validation.tested)
                        .add("jumps_validated", result.slips.validation.validated)
                        .add("epochs_failing_model_test", result.slips.validation.epochsFailingModelTest)
                        .add("validation_ratio", result.slips.validation.ratio)
                        .add("validation_success_rate", result.slips.validation.successRate)
                        .add("validation_reason", result.slips.validation.reason)
                        .add("cost_check_passed", result.slips.costCheckPassed)
                        .add("cost_check_blocks_failed", result.slips.blocksFailingCostCheck)
                        .add("merges_undone", result.slips.mergesUndone)
                        .add("burst_stretches", result.slips.burstStretches)
                        .add("burst_carrier_epochs_dropped", result.slips.burstCarriersDropped)
                        .add("cost_rise", result.slips.costRise)
                        .add("allowed_cost_rise", result.slips.allowedCostRise)
                        .add("seconds", result.slips.seconds))
      .add("hold_check", io::JsonObject()
                             .add("passed", result.holds.passed)
                             .add("checks", result.holds.rounds)
                             .add("blocks_failed", result.holds.blocksFailing)
                             .add("released", result.holds.released)
                             .add("cost_rise", result.holds.costRise))
      .add("atmosphere", io::JsonObject()
                             .add("ionosphere", result.atmosphere.ionosphereUsed)
                             .add("troposphere", result.atmosphere.troposphereUsed)
                             .add("ionosphere_asked", config.ionosphere)
                             .add("troposphere_asked", config.troposphere)
                             .add("baseline_km", result.atmosphere.baselineKm)
                             .add("height_difference_m", result.atmosphere.heightDifferenceM)
                             .add("ionosphere_sigma_m", result.atmosphere.ionosphereSigma)
                             .add("ionosphere_walk_m_per_sqrt_s", result.atmosphere.ionosphereWalk)
                             .add("wet_zenith_sigma_m", result.atmosphere.wetZenithSigma)
                             .add("wet_zenith_walk_m_per_sqrt_s", result.atmosphere.wetZenithWalk))
      .add("solver", stages)
      .add("timings", timing)
      .add("warnings", warningCounts);
  if (problem.hasImu()) {
    const ImuSession& imu = *problem.imuSession();
    const ImuAlignment& a = problem.alignment();
    std::string ids;
    io::JsonObject gyroWeights, accelWeights;
    for (const int id : imu.imusFused) {
      ids += (ids.empty() ? "" : ",") + std::to_string(id);
      gyroWeights.add(std::to_string(id), imu.gyroWeight.at(id));
      accelWeights.add(std::to_string(id), imu.accelWeight.at(id));
    }
    j.add("imu", io::JsonObject()
                     .add("imus_fused", ids)
                     .add("faults_excluded", imu.faultsExcluded)
                     .add("gyro_weights", gyroWeights)
                     .add("accel_weights", accelWeights)
                     .add("gyro_white_rad_per_sqrt_s", imu.noise.gyroWhite.mean())
                     .add("accel_white_mps_per_sqrt_s", imu.noise.accelWhite.mean())
                     .add("gyro_bias_random_walk", imu.gyroRandomWalk.mean())
                     .add("accel_bias_random_walk", imu.accelRandomWalk.mean())
                     .add("noise_model", config.imuNoise.empty() ? std::string("static stretches of the log") : config.imuNoise)
                     .add("lever_arm_m", io::JsonObject().add("x", imu.leverArm.x()).add("y", imu.leverArm.y()).add("z", imu.leverArm.z()))
                     .add("static_start_s", a.staticSeconds)
                     .add("alignment_intervals", a.intervals)
                     .add("alignment_window_s", a.windowSeconds)
                     .add("heading_observed_at_alignment", a.headingObserved)
                     .add("repreintegrated", result.repreintegrated));
  }
  if (!config.antex.empty()) j.add("antennas", antennaSummary(session, config));
  return j;
}

void writeSolveOutputs(const SessionProblem& problem, const SmootherResult& result, const io::SolveConfig& config,
                       const SolveTimings& timings, const WarningLog& warnings) {
  io::ensureDirectory(config.outputDir);
  const std::filesystem::path dir(config.outputDir);
  io::AtomicFile pos((dir / "solution.pos").string()), states((dir / "states.csv").string()),
      residuals((dir / "residuals.csv").string()), ambiguities((dir / "ambiguities.csv").string()),
      slips((dir / "slips.csv").string()), summary((dir / "summary.json").string());
  writeSolutionPos(pos.stream(), result, config, problem.session().roverDeltaHen);
  writeStatesCsv(states.stream(), result);
  writeResidualsCsv(residuals.stream(), problem);
  writeAmbiguitiesCsv(ambiguities.stream(), problem, result.fixing);
  writeSlipsCsv(slips.stream(), result.slips);
  summary.stream() << solveSummary(problem.session(), problem, result, config, timings, warnings).str() << "\n";
  for (io::AtomicFile* file : {&pos, &states, &residuals, &ambiguities, &slips, &summary}) file->commit();
  if (problem.atmosphere().any()) {
    io::AtomicFile atmosphere((dir / "atmosphere.csv").string());
    writeAtmosphereCsv(atmosphere.stream(), problem);
    atmosphere.commit();
  }
}

}  // namespace slipguard::graph
