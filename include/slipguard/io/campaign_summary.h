#pragma once
// The campaign summary: one row per session (its status, epochs, fixed share, slip decisions,
// RMS against the manifest's truth where given, the solve's wall time), as
// DIR/campaign_summary.csv and DIR/campaign_summary.json. Figures are read from the session's
// own outputs (solution.pos, slips.csv), scored as `slipguard evaluate` scores them.
#include "slipguard/io/campaign_plan.h"

#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

struct SessionSummary {
  std::string session;
  std::string status;             // done when every task of the session is done (unscored when
                                  // its outputs do not read back); else the first of failed,
                                  // running, pending found among its tasks
  std::size_t epochs = 0;         // solution epochs with GNSS (IMU-only Q 7 bridges left out)
  std::size_t fixed = 0;
  std::size_t slipsRepaired = 0, slipsNewArc = 0;
  std::optional<double> horizontalRms, verticalRms;  // m, where a truth is given
  double seconds = 0.0;           // the tasks' wall time
};

/// The rows, in the manifest's order.
std::vector<SessionSummary> summarizeCampaign(const CampaignPlan& plan);

/// Writes DIR/campaign_summary.csv and .json (atomically); returns the CSV's path.
std::string writeCampaignSummary(const CampaignPlan& plan, const std::vector<SessionSummary>& rows);

}  // namespace slipguard::io
