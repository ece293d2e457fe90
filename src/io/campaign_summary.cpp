#include "slipguard/io/campaign_summary.h"

#include "slipguard/core/error.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/campaign_task_state.h"
#include "slipguard/io/json_writer.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/truth_file.h"

#include <cstdio>
#include <filesystem>
#include <functional>

namespace slipguard::io {
namespace {

using TruthAt = std::function<std::optional<Eigen::Vector3d>(const GpsTime&)>;

void scoreSession(const CampaignPlan& plan, const CampaignSession& session, SessionSummary& row) {
  const std::string out = plan.dir + "/" + session.name;
  const std::vector<PosRecord> pos = readPosFile(out + "/solution.pos");
  std::vector<SolutionPoint> points;
  for (const PosRecord& r : pos) {
    points.push_back({r.time, r.ecef, r.quality});
    if (r.quality == 7) continue;
    ++row.epochs;
    if (r.quality == 1) ++row.fixed;
  }
  if (std::filesystem::exists(out + "/slips.csv"))
    for (const SlipDecision& d : readSlipsCsv(out + "/slips.csv")) {
      if (d.status == "repaired") ++row.slipsRepaired;
      if (d.status == "new_arc") ++row.slipsNewArc;
    }
  std::vector<TruthRecord> truth;
  TruthAt truthAt;
  if (!session.truthCsv.empty()) {
    truth = readTruthCsv(session.truthCsv);
    truthAt = [&truth](const GpsTime& t) -> std::optional<Eigen::Vector3d> {
      Eigen::Vector3d p;
      if (interpolateTruth(truth, t, p)) return p;
      return std::nullopt;
    };
  } else if (session.truthEcef) {
    const Eigen::Vector3d point = *session.truthEcef;
    truthAt = [point](const GpsTime&) { return std::optional<Eigen::Vector3d>(point); };
  }
  if (!truthAt) return;
  const AccuracyScore score = scoreAccuracy(points, truthAt);
  if (score.epochs == 0) return;
  row.horizontalRms = score.horizontalRms;
  row.verticalRms = score.verticalRms;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::vector<SessionSummary> summarizeCampaign(const CampaignPlan& plan) {
  std::vector<SessionSummary> rows;
  for (const CampaignSession& session : plan.sessions) {
    SessionSummary row;
    row.session = session.name;
    bool allDone = true;
    for (const CampaignTask& task : plan.tasks) {
      if (task.session != session.name) continue;
      const TaskStatus s = taskStatus(plan, task);
      row.seconds += s.seconds;
      if (s.state != TaskState::Done) {
        if (allDone) row.status = taskStateName(s.state);
        allDone = false;
      }
    }
    if (allDone) {
      row.status = "done";
      try {
        scoreSession(plan, session, row);
      } catch (const Error& e) {  // the session's outputs do not read back: say so, score the others
        std::fprintf(stderr, "warning: campaign summary: session %s not scored: %s\n", session.name.c_str(), e.what());
        SessionSummary unscored;
        unscored.session = session.name;
        unscored.status = "unscored";
        unscored.seconds = row.seconds;
        row = unscored;
      }
    }
    rows.push_back(row);
  }
  return rows;
}

std::string writeCampaignSummary(const CampaignPlan& plan, const std::vector<SessionSummary>& rows) {
  const std::string csvPath = plan.dir + "/campaign_summary.csv";
  AtomicFile csv(csvPath);
  csv.stream() << "session,status,epochs,fixed,fixed_pct,slips_repaired,slips_new_arc,h_rms_m,v_rms_m,solve_s\n";
  std::vector<JsonObject> sessions;
  for (const SessionSummary& r : rows) {
    const bool done = r.status == "done";
    const double pct = r.epochs ? 100.0 * r.fixed / r.epochs : 0.0;
    csv.stream() << r.session << "," << r.status << ",";
    if (done)
      csv.stream() << r.epochs << "," << r.fixed << "," << fixed(pct, 2) << "," << r.slipsRepaired << "," << r.slipsNewArc;
    else
      csv.stream() << ",,,,";
    csv.stream() << "," << (r.horizontalRms ? fixed(*r.horizontalRms, 4) : "") << ","
                 << (r.verticalRms ? fixed(*r.verticalRms, 4) : "") << "," << fixed(r.seconds, 2) << "\n";
    JsonObject o;
    o.add("session", r.session).add("status", r.status);
    if (done)
      o.add("epochs", r.epochs).add("fixed", r.fixed).add("fixed_pct", pct).add("slips_repaired", r.slipsRepaired)
          .add("slips_new_arc", r.slipsNewArc);
    if (r.horizontalRms) o.add("h_rms_m", *r.horizontalRms).add("v_rms_m", *r.verticalRms);
    o.add("solve_s", r.seconds);
    sessions.push_back(o);
  }
  csv.commit();
  AtomicFile json(plan.dir + "/campaign_summary.json");
  json.stream() << JsonObject().add("campaign", plan.dir).add("sessions", sessions).str() << "\n";
  json.commit();
  return csvPath;
}

}  // namespace slipguard::io
