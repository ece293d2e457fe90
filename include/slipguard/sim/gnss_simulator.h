#pragma once
// The GNSS side of a scenario: code, carrier and Doppler (and C/N0) for the rover antenna (on
// the moving board) and the static base, on each system's configured carriers, from broadcast
// ephemerides, written as RINEX 3.04 with gnss::RinexObsWriter.
//
// For receiver r, satellite s and carrier f (wavelength lambda), at the receiver's time tag t
// (true reception time t - dt_r):
//   P   = rho + c (dt_r - dt_s) + I_f + T + c TGD_f + MP_P + e_P
//   L   = (rho + c (dt_r - dt_s) - I_f + T + MP_L + e_L) / lambda + N + phi_r
//   D   = -(rho_dot + c (dt_r_dot - dt_s_dot)) / lambda + e_D
// rho: geometric range from the satellite at transmit time (light time iterated) to the
// receiver at reception, with the Sagnac term (gnss::geometricRange); dt_s: broadcast clock incl.
// the relativistic term; I_f = I_L1 (f_L1/f)^2 from the broadcast Klobuchar model, plus at the
// rover a residual proportional to the baseline (so double differences keep an ionospheric
// error that grows with baseline length); T: Saastamoinen at each receiver's height; MP:
// first-order Gauss-Markov multipath, larger at low elevation; e: white noise scaled by
// 1/sin(elevation); N: an integer per continuous arc; phi_r: a fractional phase offset per
// receiver and carrier (common to all satellites, it cancels in double differences).
//
// At the rover only: outages (all satellites, or a low-elevation azimuth sector), after which a
// returning satellite has new ambiguities and LLI set ("reacquisition"), and injected integer
// slips (listed, or random with LLI flagged with a probability) - all recorded for
// slips_truth.csv.
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/io/progress.h"
#include "slipguard/sim/output_files.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/trajectory.h"

#include <string>
#include <vector>

namespace slipguard::sim {

struct GnssRunSummary {
  std::size_t epochs = 0;
  std::size_t roverSatellites = 0;
  std::size_t injected = 0;
  std::size_t reacquisitions = 0;
  std::size_t skippedListedSlips = 0;  // listed slips on a satellite not tracked at that time
};

class GnssSimulator {
 public:
  GnssSimulator(const Scenario& scenario, const Trajectory& trajectory, const gnss::EphemerisStore& ephemerides,
                const gnss::IonosphereCoefficients& ionosphere);

  /// Simulates every epoch and writes rover.obs and base.obs; `progress` (stage "gnss") is told
  /// the epochs done.
  GnssRunSummary run(const std::string& roverPath, const std::string& basePath, const io::ProgressFn& progress = {});

  /// The slips of the rover (injected and reacquisitions), after run().
  const std::vector<SlipRecord>& slips() const { return slips_; }
  /// Every carrier's integer ambiguity (rover and base) from the epoch it holds, after run().
  const std::vector<AmbiguityTruthRecord>& ambiguities() const { return ambiguities_; }
  /// Both receivers' residual zenith wet delay per epoch, after run() (empty: the scenario has none).
  const std::vector<WetDelayTruthRecord>& wetDelays() const { return wetDelays_; }
  /// Every satellite's L1 slant ionosphere at both receivers per epoch, after run().
  const std::vector<IonosphereTruthRecord>& ionosphere() const { return ionosphereTruth_; }

 private:
  const Scenario& scenario_;
  const Trajectory& trajectory_;
  const gnss::EphemerisStore& ephemerides_;
  gnss::IonosphereCoefficients ionosphere_;
  std::vector<gnss::SatId> satellites_;
  std::vector<SlipRecord> slips_;
  std::vector<AmbiguityTruthRecord> ambiguities_;
  std::vector<WetDelayTruthRecord> wetDelays_;
  std::vector<IonosphereTruthRecord> ionosphereTruth_;
};

}  // namespace slipguard::sim
