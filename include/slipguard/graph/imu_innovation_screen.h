#pragma once
// The IMU-predicted slip test of the draft (equations 16-17: nu = y - h(x^-), slip where
// nu^2 > n q), in graph form: after a float solve of an IMU session, the solved state at GNSS
// epoch j = k-1 is carried to epoch k by the preintegrated IMU alone, and the carrier change
// from j to k is compared with the change of range that prediction implies.
//
// Single difference (rover - base) of satellite s, signal c, time-differenced:
//   nu_s = lambda (phi_k - phi_j) - [(rho(s_k, a_pred) - B_k + T_k) - (rho(s_j, a_j) - B_j + T_j)]
// a_pred = p_pred + R_pred l the predicted antenna (ins::predict from the solved p, v, q, bias
// at j), a_j the solved antenna at j, rho the Sagnac range, B the base range, T the rover-base
// troposphere. nu_s still holds the change of the receivers' clock difference, common to every
// satellite of a system and signal: it is removed by differencing against a pivot satellite of
// the epoch's carrier DD set (its reference where the reference was tracked at j too, else the
// set's satellite of smallest variance), d_i = nu_i - nu_pivot. Why the DD and not a median
// common term: the DD's covariance is exact (the set's, the one the carrier factors use), and
// it is the quantity the slip stage repairs; a median's variance is only approximate.
//
// Variance of d_i:
//   q_i = 2 C_ii                                    carrier noise of the two epochs (the set's
//                                                   DD covariance in m^2; SD variances recovered
//                                                   from it where the pivot is not the reference)
//       + g^T (J P J^T) g                           g = u_i - u_pivot (lines of sight at k),
//                                                   P the preintegration covariance [dphi dV dP],
//                                                   J = [-R_pred [l]x, 0, C_j]: position and,
//                                                   through the lever arm, attitude.
// The solved state at j is taken as known: its error cancels in the time difference except
// through the velocity (mm/s after a smoothing, mm over 1 s against ~1 cm of carrier noise).
//
// Test: statistic |d_i| / sqrt(q_i) against the two-sided normal quantile z of `falseAlarm`
// (z^2 is the chi-square quantile of 1 dof: the draft's nu^2 > n q with n = z^2, the false-alarm
// probability per DD fixing n). jumpCycles = d_i / lambda.
//
// Attribution: a slip on the pivot shows on every DD of its set with the same size. The pivot
// hypothesis takes the pivot's jump as -median(d_i) and re-tests every DD with it removed; where
// it clears at least two flagged DDs (more than any other satellite's own slip can explain), the
// candidate is on the pivot's arc and the DDs still flagged after removing it go to their own
// satellites. A pivot whose own arc breaks at k (LLI, a pre-screen, a gap) is taken first even
// where it clears a single DD; otherwise, with one DD, a pivot slip cannot be told from the
// other satellite's: it goes to the other satellite.
//
// Arcs: the test pairs the carriers of one satellite and signal at j and k whatever their arcs
// (an LLI flag or a pre-screen has already started a new arc at k): the candidate is then on the
// new arc at its first epoch, and its jumpCycles is the jump between the arc before
// (AmbiguityArc::previous) and the new one, which the slip stage needs to repair it.
#include "slipguard/graph/session_problem.h"
#include "slipguard/graph/slip_candidate.h"

#include <string>
#include <vector>

namespace slipguard::graph {

struct ImuInnovationOptions {
  double falseAlarm = 1e-4;  // per DD tested
  double maxInterval = 1.5;  // s: GNSS epochs further apart are not paired
};

/// One DD of the time-differenced carrier against the IMU prediction (units m, m^2).
struct ImuInnovation {
  int epoch = -1, previousEpoch = -1;  // session epochs k and j
  gnss::SatId sat, pivot;
  std::string code;                    // rover carrier code
  double wavelength = 0, pivotWavelength = 0;  // m, each satellite's own (they differ for GLONASS FDMA)
  int arc = -1, pivotArc = -1;         // the problem's arcs at k
  bool arcBreaks = false, pivotArcBreaks = false;  // a different arc at j
  double innovation = 0;               // d_i
  double carrierVariance = 0, positionVariance = 0, attitudeVariance = 0;
  double variance() const { return carrierVariance + positionVariance + attitudeVariance; }
  double normalized() const;           // d_i / sqrt(q_i)
};

/// Every DD innovation of the session, grouped by epoch and DD set (one pivot per group).
/// Empty without an IMU session.
std::vector<ImuInnovation> imuInnovations(const SessionProblem& problem, const ImuInnovationOptions& options);

/// The test and the attribution of the header: candidates with detector "imu_innovation".
std::vector<SlipCandidate> screenImuInnovations(const SessionProblem& problem, const ImuInnovationOptions& options);

}  // namespace slipguard::graph
