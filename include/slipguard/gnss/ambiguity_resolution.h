#pragma once
// Validated integer ambiguity resolution on top of LAMBDA (lambda.h): full, partial and
// wide-lane-first fixing.
//
// Validation of an (sub)set with float a, covariance Q (Verhagen & Teunissen 2013, "The ratio
// test for future GNSS ambiguity resolution", GPS Solutions 17; Teunissen 1999 for P_B):
//   ratio  = F(z2) / F(z1)   with F(z) = (a - z)^T Q^{-1} (a - z), z1, z2 the best and second
//            best integer vectors (F(z1) = 0 gives ratio = +infinity);
//   P_B    = bootstrapping success rate of the decorrelated subset (a lower bound of P_ILS).
// The set is accepted when ratio > ratioThreshold AND P_B > minSuccessRate.
//
// Partial fixing (Teunissen, Joosten & Tiberius 2000 style, ordered by variance): if a set
// fails, drop the ambiguity with the largest variance Q_ii (ties: the higher index) and retry,
// until it validates or fewer than minFixed remain. Each attempt is one O(n^3) LAMBDA call, so
// after 64 single drops the number dropped doubles, and a bisection then finds the smallest
// number dropped that validates (O(log n) attempts for sessions of 1000+ DDs).
//
// Wide lane first (Melbourne-Wubbena-style cascade, in the ambiguity domain): with W the m x n
// matrix of rows e_i1 - e_i2, w = W a, Q_ww = W Q W^T, Q_aw = Q W^T. The wide lanes are
// resolved (with partial fixing); with F the fixed ones,
//   a_c = a - Q_aF Q_FF^{-1} (w_F - w_F_fixed),   Q_c = Q - Q_aF Q_FF^{-1} Q_Fa.
// Q_c is singular along the fixed wide lanes (N_i2 = N_i1 - w exactly), so step 2 resolves the
// reduced set "all indices except the i2 of fixed wide lanes" with resolveAmbiguities on
// (a_c, Q_c) restricted to it, and maps each fixed i1 to N_i2 = N_i1 - w_fixed. The final
// ratio is that of that conditional problem; the final success rate is P_B of the fixed wide
// lanes times P_B of the conditional problem (all the integers are right only if the wide lanes
// are), and that product is what minSuccessRate validates: step 2 runs with minSuccessRate /
// P_B(wide lanes). tests/gnss/fixing_monte_carlo_test.cpp compares it with the observed failures.
//
// Errors: non-finite a or Q, size mismatch, Q not symmetric positive definite, and pair indices
// out of range or used twice throw slipguard::Error. Too few ambiguities is not an error
// (fixed = false with a reason).
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

struct AmbiguityResolutionOptions {
  double ratioThreshold = 3.0;     // second-best / best squared norm must exceed this
  double minSuccessRate = 0.999;   // bootstrapping success rate of the subset must exceed this
  int minFixed = 4;                // never fix fewer ambiguities than this
};

struct AmbiguityResolution {
  bool fixed = false;
  std::vector<int> fixedIndices;   // into the input vector, ascending
  Eigen::VectorXd integers;        // the fixed values, one per fixedIndices entry
  double ratio = 0.0, successRate = 0.0;  // of the accepted subset, or of the last one tried
  int attempts = 0;                // subsets tried
  std::string reason;              // why not fixed (empty when fixed)
};

/// Full, then partial fixing: if the whole set does not validate (ratio AND success rate), drop the
/// worst-determined ambiguities (largest variance, Q diagonal) and retry, until it validates or fewer
/// than minFixed remain (one at a time, then doubling and bisection, as above). A subset whose search exceeds kMaxSearchNodes counts as not validated.
AmbiguityResolution resolveAmbiguities(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                       const AmbiguityResolutionOptions& options = {});

/// Wide-lane first: `pairs` lists (i1, i2) = indices of the L1 and the L2 (or L5) DD ambiguity of the
/// same satellite pair (cycles of each). Step 1 fixes the wide lanes w = N1 - N2 (their covariance
/// from Q, partial fixing as above); step 2 conditions a and Q on the fixed wide lanes
/// (a_c = a - Q_aw Q_ww^{-1}(w_float - w_fixed), Q_c = Q - Q_aw Q_ww^{-1} Q_wa) and resolves all
/// ambiguities with resolveAmbiguities. Ambiguities not in any pair go only to step 2.
/// final.successRate = P_B(fixed wide lanes) x P_B(conditional subset), validated against
/// minSuccessRate as a whole.
/// If no wide lane validates, falls back to resolveAmbiguities on (a, Q).
struct WideLaneFirstResolution {
  AmbiguityResolution wideLane, final;  // wideLane.fixedIndices index into `pairs`
  int wideLanesFixed = 0;
};
WideLaneFirstResolution resolveWideLaneFirst(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                             const std::vector<std::pair<int, int>>& pairs,
                                             const AmbiguityResolutionOptions& options = {});

}  // namespace slipguard::gnss
