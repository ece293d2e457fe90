#include "slipguard/graph/chunked_outputs.h"

#include "slipguard/graph/solve_outputs.h"
#include "slipguard/io/pos_file.h"

#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace slipguard::graph {
namespace {

bool inside(const GpsTime& t, const std::optional<GpsTime>& from, const std::optional<GpsTime>& to) {
  return (!from || t - *from >= 0.0) && (!to || t - *to < 0.0);
}

std::string cycles(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

}  // namespace

ChunkText chunkTextOf(const SessionProblem& problem, const SmootherResult& result, std::vector<ArcPiece> pieces,
                      const std::optional<GpsTime>& from, const std::optional<GpsTime>& to) {
  ChunkText text;
  const auto& states = problem.states();
  int firstEpoch = static_cast<int>(states.size()), endEpoch = 0;
  for (int k = 0; k < static_cast<int>(states.size()); ++k)
    if (inside(states[static_cast<std::size_t>(k)].time, from, to)) firstEpoch = std::min(firstEpoch, k), endEpoch = k + 1;
  if (endEpoch == 0) firstEpoch = 0;

  std::ostringstream pos, st, res, slips;
  for (int k = firstEpoch; k < endEpoch; ++k) {
    const EpochSolution& e = result.epochs[static_cast<std::size_t>(k)];
    io::writePosRecord(pos, posRecordOf(e, problem.session().roverDeltaHen), io::PosFormat::LatLonHeight);
    writeStatesRow(st, e, result.imu);
  }
  if (endEpoch > firstEpoch) {
    text.counts = countEpochs(std::vector<EpochSolution>(result.epochs.begin() + firstEpoch, result.epochs.begin() + endEpoch));
    text.epochs = static_cast<std::size_t>(endEpoch - firstEpoch);
  }
  std::vector<int> arcIds(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) arcIds[i] = pieces[i].sessionArc;
  writeResidualRows(res, problem, ResidualSpan{firstEpoch, endEpoch, &arcIds});
  for (const auto& f : problem.factors())
    if (f.epoch >= firstEpoch && f.epoch < endEpoch) ++text.factors[toString(f.kind)];
  for (const auto& d : result.slips.decisions)
    if (inside(d.time, from, to)) {
      writeSlipRow(slips, d);
      ++text.slipStatus[d.status];
      ++text.slipDecisions;
    }
  text.pos = pos.str();
  text.states = st.str();
  text.residuals = res.str();
  text.slips = slips.str();

  // Each piece's observed epochs inside the span (ambiguities.csv's `epochs`).
  const Session& session = problem.session();
  text.writtenEpochs.assign(pieces.size(), 0);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const ArcPiece& p = pieces[i];
    for (int k = std::max(p.firstEpoch, firstEpoch); k <= std::min(p.lastEpoch, endEpoch - 1); ++k)
      for (const auto& c : session.epochs[static_cast<std::size_t>(k)].carriers)
        if (c.sat == p.sat && c.code == p.code) {
          ++text.writtenEpochs[i];
          break;
        }
  }
  text.pieces = std::move(pieces);

  ChunkRecord& r = text.record;
  r.first = states.front().time;
  r.last = states.back().time;
  r.from = from;
  r.to = to;
  r.epochs = states.size();
  r.writtenEpochs = text.epochs;
  r.fixedEpochs = text.counts.fixed;
  r.arcs = text.pieces.size();
  r.fixingReason = result.fixing.reason;
  r.converged = result.converged;
  r.covarianceComputed = result.covarianceComputed;
  r.ratio = result.fixing.ratio;
  return text;
}

ChunkedOutputs::ChunkedOutputs(const io::SolveConfig& config, const Session& session, bool imu)
    : config_(config), imu_(imu) {
  io::ensureDirectory(config.outputDir);
  const std::filesystem::path dir(config.outputDir);
  pos_ = std::make_unique<io::AtomicFile>((dir / "solution.pos").string());
  states_ = std::make_unique<io::AtomicFile>((dir / "states.csv").string());
  residuals_ = std::make_unique<io::AtomicFile>((dir / "residuals.csv").string());
  ambiguities_ = std::make_unique<io::AtomicFile>((dir / "ambiguities.csv").string());
  slips_ = std::make_unique<io::AtomicFile>((dir / "slips.csv").string());
  summary_ = std::make_unique<io::AtomicFile>((dir / "summary.json").string());
  std::vector<std::string> header = solutionPosHeader(imu, config, session.roverDeltaHen);
  header.push_back("chunks    : " + std::to_string(config.chunkSeconds) + " s, overlap " +
                   std::to_string(config.overlapSeconds) + " s, stitched at the overlaps' middles");
  io::writePosHeader(pos_->stream(), io::PosFormat::LatLonHeight, header);
  writeStatesHeader(states_->stream(), imu);
  writeResidualsHeader(residuals_->stream());
  writeSlipsHeader(slips_->stream());
}

void ChunkedOutputs::commit(ChunkText chunk) {
  pos_->stream() << chunk.pos;
  states_->stream() << chunk.states;
  residuals_->stream() << chunk.residuals;
  slips_->stream() << chunk.slips;
  for (const auto& [k, v] : chunk.factors) factors_[k] += v;
  for (const auto& [k, v] : chunk.slipStatus) slipStatus_[k] += v;
  slipDecisions_ += chunk.slipDecisions;
  epochs_ += chunk.epochs;
  counts_.fixed += chunk.counts.fixed;
  counts_.floating += chunk.counts.floating;
  counts_.codeOnly += chunk.counts.codeOnly;
  counts_.bridged += chunk.counts.bridged;
  for (std::size_t i = 0; i < chunk.pieces.size(); ++i) {
    const ArcPiece& p = chunk.pieces[i];
    const auto [it, added] = rows_.try_emplace(p.sessionArc);
    SessionArcRow& row = it->second;
    if (added) {
      row.sat = p.sat;
      row.code = p.code;
      row.baseCode = p.baseCode;
      row.start = p.start;
      row.first = p.first;
      row.last = p.last;
      row.fdma = p.fdma;
    }
    if (p.first - row.first < 0.0) row.first = p.first, row.start = p.start;
    if (p.last - row.last > 0.0) row.last = p.last;
    const std::size_t written = chunk.writtenEpochs[i];
    row.epochs += written;
    if (row.hasMain && written <= row.mainEpochs) continue;
    // DD(session) = N_S(arc) - N_S(ref) = DD(chunk) - offset(piece) + offset(ref piece).
    const ArcPiece& ref = chunk.pieces[static_cast<std::size_t>(p.ref)];
    const long long shift = ref.offset - p.offset;
    row.hasMain = true;
    row.mainEpochs = written;
    row.ref = ref.sessionArc;
    row.floatDd = p.floatDd ? std::optional<double>(*p.floatDd + static_cast<double>(shift)) : std::nullopt;
    row.sigma = p.sigma;
    row.fixedDd = p.fixedDd ? std::optional<long long>(*p.fixedDd + shift) : std::nullopt;
  }
  chunks_.push_back(chunk.record);
}

void ChunkedOutputs::finish(const Session& session, const WarningLog& warnings, const io::JsonObject& timings,
                            std::size_t rejoins) {
  // Rows of arcs with written epochs, and the references they name.
  std::set<int> keep;
  for (const auto& [id, row] : rows_)
    if (row.epochs > 0) keep.insert(id), keep.insert(row.ref);
  // Session-wide ids as residuals.csv has them (a piece wholly inside a neighbour's span leaves
  // its id unused).
  auto& out = ambiguities_->stream();
  out << "arc,sat,signal,base_signal,first_gpst,last_gpst,epochs,start,ref_arc,float_dd_cycles,sigma_cycles,"
         "fixed_dd_cycles\n";
  std::size_t& dds = dds_;
  std::size_t& fixedDds = fixedDds_;
  writtenArcs_ = keep.size();
  for (const int id : keep) {
    const SessionArcRow& row = rows_.at(id);
    ++arcStarts_[row.start];
    out << id << ',' << row.sat.toString() << ',' << row.code << ',' << row.baseCode << ','
        << row.first.toString() << ',' << row.last.toString() << ',' << row.epochs << ',' << row.start << ','
        << row.ref << ',';
    if (row.fdma || !row.floatDd) {
      out << ",,";
    } else {
      out << cycles(*row.floatDd) << ',' << cycles(row.sigma.value_or(0.0)) << ',';
      if (row.fixedDd) out << *row.fixedDd;
    }
    out << '\n';
    if (row.ref != id && !row.fdma) {
      ++dds;
      fixedDds += row.fixedDd.has_value();
    }
  }
  const EpochCounts& counts = counts_;
  io::JsonObject factors, slips, starts, warningCounts, bands, preScreens;
  for (const auto& [k, v] : session.preScreenFlags) preScreens.add(k, v);
  for (const auto& [k, v] : factors_) factors.add(k, v);
  for (const auto& [k, v] : arcStarts_) starts.add(k, v);
  for (const auto& [k, v] : warnings.counts()) warningCounts.add(k, v);
  for (const auto& [system, list] : session.bands) bands.add(std::string(1, system), std::string(list.begin(), list.end()));
  const auto status = [&](const char* s) {
    const auto it = slipStatus_.find(s);
    return it == slipStatus_.end() ? std::size_t{0} : it->second;
  };
  slips.add("enabled", config_.slipRepair)
      .add("decisions", slipDecisions_)
      .add("repaired", status("repaired"))
      .add("new_arcs", status("new_arc"))
      .add("rejected", status("rejected"));
  bool converged = true, covariance = true;
  std::vector<io::JsonObject> chunks;
  for (const auto& c : chunks_) {
    converged = converged && c.converged;
    covariance = covariance && c.covarianceComputed;
    io::JsonObject j;
    j.add("index", c.index)
        .add("first_gpst", c.first.toString())
        .add("last_gpst", c.last.toString())
        .add("written_from_gpst", c.from ? c.from->toString() : std::string())
        .add("written_to_gpst", c.to ? c.to->toString() : std::string())
        .add("epochs", c.epochs)
        .add("written_epochs", c.writtenEpochs)
        .add("fixed_epochs", c.fixedEpochs)
        .add("arcs", c.arcs)
        .add("arcs_shared_with_previous", c.sharedArcs)
        .add("integers_compared", c.comparedIntegers)
        .add("integers_disagreeing", c.disagreeingIntegers)
        .add("joined", c.joined)
        .add("converged", c.converged)
        .add("ratio", c.ratio)
        .add("fixing_reason", c.fixingReason)
        .add("seconds", c.seconds);
    chunks.push_back(j);
  }
  io::JsonObject j;
  j.add("mode", std::string("batch"))
      .add("chunked", true)
      .add("chunk_s", config_.chunkSeconds)
      .add("overlap_s", config_.overlapSeconds)
      .add("epochs", epochs_);
  addSessionCounts(j, session, preScreens, counts)
      .add("fix_rate", epochs_ == counts.bridged ? 0.0 : static_cast<double>(counts.fixed) / (epochs_ - counts.bridged))
      .add("converged", converged)
      .add("covariance_computed", covariance)
      .add("systems", config_.systems)
      .add("frequencies", config_.frequencies)
      .add("bands", bands)
      .add("factors", factors)
      .add("arcs", keep.size())
      .add("arc_starts", starts)
      .add("ambiguity_resolution", io::JsonObject().add("dd_ambiguities", dds).add("fixed", fixedDds))
      .add("slips", slips)
      .add("rejoined_chunks", rejoins)
      .add("chunks", chunks)
      .add("timings", timings)
      .add("warnings", warningCounts);
  if (!config_.antex.empty()) j.add("antennas", antennaSummary(session, config_));
  summary_->stream() << j.str() << "\n";
  for (auto* file : {pos_.get(), states_.get(), residuals_.get(), ambiguities_.get(), slips_.get(), summary_.get()})
    file->commit();
}

}  // namespace slipguard::graph
