#pragma once
// The observations of a whole session, prepared for the graph: rover and base epochs paired
// in time, the rover's single-point solution (the initial state), the satellite positions at
// each receiver's own transmit time, the double differences of the selected signals, and
// each satellite's single-differenced carrier (what the ambiguity arcs are made of).
//
// Geometry: a satellite's position is taken at its transmit time t_rx - P/c - dt_sat, which
// needs no receiver clock (P contains it), in the ECEF frame of that instant; the factors add
// the Sagnac term for the rover, this file for the base. The DD troposphere is the difference
// of Saastamoinen at both receivers (rover at its SPP position: a metre off changes it < 1 mm).
// No ionosphere model here: it cancels over short baselines; beyond, the batch estimates it
// (and a residual wet delay) as states of its own (graph/atmosphere_model.h).
// Pre-screens, in this order: where a satellite has two bands, a jump of its single-differenced
// geometry-free (gnss/geometry_free_screen.h) or Melbourne-Wubbena combination (gnss/
// melbourne_wubbena_screen.h; needs both codes) flags both bands; where both receivers give the
// carrier's Doppler, a phase change that the Doppler does not explain (gnss/doppler_phase_screen.h)
// flags that carrier. The first screen that fires on a carrier is recorded in it
// (CarrierSingleDifference::preScreen) and its arc restarts there.
// The slip stage (graph/slip_stage.h) then estimates the jump and repairs it or keeps the break.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/double_difference.h"
#include "slipguard/gnss/observation_source.h"
#include "slipguard/gnss/spp.h"
#include "slipguard/io/progress.h"
#include "slipguard/io/solve_config.h"

#include <Eigen/Core>

#include <array>
#include <functional>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::graph {

/// One satellite as both receivers see it at one epoch.
struct SatelliteGeometry {
  Eigen::Vector3d roverSat = Eigen::Vector3d::Zero();  // at the rover's transmit time (ECEF of that instant)
  Eigen::Vector3d roverSatVelocity = Eigen::Vector3d::Zero();
  double baseRange = 0;       // m, geometric + Sagnac from the base
  double baseRangeRate = 0;   // m/s, the base standing still
  double roverTroposphere = 0, baseTroposphere = 0;  // m, slant Saastamoinen
  double elevation = 0;       // rad, at the rover
  // Antennas (antex: in the config; zero without): per RINEX band digit, the range the rover's
  // phase centre adds to the range from its ARP minus the same at the base (-PCO . e + PCV each,
  // gnss/receiver_antennas.h; the rover's line of sight from its SPP position).
  std::array<double, 10> antennaRange{};
};

/// A pre-screen that flagged a carrier as slipped: its test statistic and threshold (same units).
struct PreScreenFlag {
  std::string detector;  // "geometry_free", "melbourne_wubbena", "doppler", ...
  double statistic = 0, threshold = 0;
};

/// How the slip stage links a carrier to the arc before it (overriding the flags and gaps).
enum class ArcLink {
  Auto,      // the flags and gaps decide (ambiguity_arc.h)
  Break,     // a new arc starts here (a slip candidate of the graph)
  Continue,  // the arc before goes on (a repaired slip or a cleared candidate)
};

/// The single-differenced (rover - base) carrier of one satellite and signal at one epoch.
struct CarrierSingleDifference {
  gnss::SatId sat;
  char band = '1';
  std::string code, baseCode;  // rover and base carrier codes ("L1C", "L1X")
  double wavelength = 0;       // m
  double phaseCycles = 0;      // rover - base carrier, cycles
  double codeMetres = 0;       // rover - base code of the same attribute, m (NaN when absent)
  double dopplerHz = std::numeric_limits<double>::quiet_NaN();  // rover - base Doppler of the same
                                                                // attribute, Hz (NaN when absent)
  bool lossOfLock = false;     // LLI bit 0 at either receiver
  bool halfCycle = false;      // LLI bit 1 at either receiver: a half-cycle ambiguity not yet resolved
  std::optional<PreScreenFlag> preScreen;  // the first pre-screen that flagged a slip here
  ArcLink link = ArcLink::Auto;
  bool floatOnly = false;  // the arc starting here stays float (a half-cycle jump, or GLONASS FDMA: not an integer)
};

struct SessionEpoch {
  GpsTime time;
  bool sppValid = false, velocityValid = false;
  Eigen::Vector3d sppPosition = Eigen::Vector3d::Zero();  // ECEF, the initial state
  Eigen::Vector3d sppVelocity = Eigen::Vector3d::Zero();
  std::map<gnss::SatId, SatelliteGeometry> geometry;
  std::vector<gnss::DoubleDifferenceSet> sets;  // code, carrier, Doppler of the selected bands
  std::vector<CarrierSingleDifference> carriers;
  bool imuOnly = false;  // inserted in a GNSS gap of an IMU session: a state with no GNSS factor
  bool roverOnly = false;  // after the base file ended (SessionReader's continueWithoutBase): SPP only
  double baseAgeSeconds = 0;  // rover time - time of the base epoch used (the age of differential)
  int sppSatellites = 0;
};

struct Session {
  Eigen::Vector3d basePosition = Eigen::Vector3d::Zero();
  std::string basePositionSource;  // "config" or "header" (base_position: header)
  // Each end's ANTENNA: DELTA H/E/N (m: up, east, north; the header's unless the config gives
  // one). The base's ARP is basePosition (the marker) + its delta, rotated to ECEF there; the
  // base's modelled ranges start from it. The rover's states are its ARP; solution.pos is its
  // marker, the ARP - its delta at every epoch (as RTKLIB's with the header's delta applied);
  // states.csv stays the estimated ARP.
  Eigen::Vector3d baseDeltaHen = Eigen::Vector3d::Zero(), roverDeltaHen = Eigen::Vector3d::Zero();
  Eigen::Vector3d baseArp = Eigen::Vector3d::Zero();
  // Antennas (config antex:; empty without): "TYPE RADOME" of each end as asked for (the header's
  // or the config's) and the ANTEX entry used.
  std::string roverAntenna, baseAntenna;
  std::string roverAntennaUsed, baseAntennaUsed;  // the file's entry ("TYPE NONE" after a radome fallback; "" if none)
  // The base's own single-point solution (the median of its first kBaseSppEpochs valid ones)
  // and its distance from basePosition, checked against kMaxBaseSppOffsetM.
  Eigen::Vector3d baseSpp = Eigen::Vector3d::Zero();
  double baseSppOffsetM = std::numeric_limits<double>::quiet_NaN();
  int baseSppEpochs = 0;
  std::size_t interpolatedBaseEpochs = 0;  // rover epochs whose base epoch was interpolated (a slower base)
  double interval = 1.0;  // s, the rover's nominal epoch interval
  std::vector<SessionEpoch> epochs;  // paired epochs with at least one double difference
  std::map<char, std::vector<char>> bands;  // system -> bands used, in priority order
  std::size_t roverEpochs = 0, baseEpochs = 0, pairedEpochs = 0, epochsWithoutDd = 0, sppFailures = 0;
  std::size_t roverOnlyEpochs = 0;  // delivered after the base ended (continueWithoutBase)
  std::size_t awaitingEphemeris = 0;  // satellite-epochs left out: ephemeris not yet broadcast (realTimeEphemerides)
  std::map<std::string, std::size_t> preScreenFlags;  // carriers flagged, by detector
};

/// Bands of each system in the order `frequencies: N` takes them (the first N that both
/// receivers track): GPS/QZSS L1, L2, L5; Galileo E1, E5b, E5a; BeiDou B1I, B2I, B3I; GLONASS
/// G1, G2.
std::vector<char> bandPriority(char system);

/// The session of `config` one epoch at a time (the window mode's streaming input): the RINEX
/// files are read incrementally, so memory does not grow with the session; the navigation
/// files are read whole at construction (a day of broadcast ephemerides is small).
/// The constructor throws slipguard::Error for the header-level problems readSession names.
inline constexpr const char* kWarnAwaitingEphemeris = "ephemeris_not_yet_broadcast";
/// The base position given (or the header's) must lie within this of the base's own single-point
/// solution (a wrong datum, a forgotten antenna height, another station's coordinates: tens of
/// metres to kilometres; an SPP is good to a few metres), over its first this many epochs.
inline constexpr double kMaxBaseSppOffsetM = 30.0;
inline constexpr int kBaseSppEpochs = 10;
/// A base epoch is interpolated between two base epochs at most this far apart (a CORS at 30 s;
/// a longer gap is an outage, and the rover's epochs in it are left out).
inline constexpr double kMaxBaseInterpolationGapS = 60.0;
/// A GLONASS satellite-epoch left out: its frequency channel (so its wavelength) is unknown.
inline constexpr const char* kWarnGlonassChannelUnknown = "glonass_channel_unknown";

struct SessionReaderOptions {
  /// When the base file ends before the rover's, go on with the rover's epochs (roverOnly, their
  /// SPP; baseAgeSeconds from the last base epoch) with a warning, as a real-time receiver whose
  /// corrections stopped; else the session ends with the base.
  bool continueWithoutBase = false;
  /// Each epoch uses only the ephemerides broadcast by its time (EphemerisStore::setReceivedBy),
  /// as a real-time receiver: a satellite waits for its first one (counted warning
  /// kWarnAwaitingEphemeris), a newer toe is taken when it is broadcast, not before.
  bool realTimeEphemerides = false;
  /// NTRIP streams: the GGA sentence sent upstream every gga_interval_s (called on the
  /// streams' threads; "" sends none yet).
  std::function<std::string()> gga;
  /// Only the rover epochs in [from, to] (a chunk of a chunked batch solved again, graph/
  /// chunked_run.h): the epochs before `from` are paired and skipped without any processing (no
  /// single-point solution, no pre-screen), next() ends after `to`; the files are still read in
  /// order, one epoch at a time, so memory does not grow with what is skipped.
  std::optional<GpsTime> from, to;
};

class SessionReader {
 public:
  SessionReader(const io::SolveConfig& config, WarningLog& warnings, const SessionReaderOptions& options = {});
  ~SessionReader();
  SessionReader(const SessionReader&) = delete;
  SessionReader& operator=(const SessionReader&) = delete;

  /// The next paired epoch with at least one double difference; false at the end of either file.
  bool next(SessionEpoch& epoch);
  /// Base position, bands and interval (known after construction), counts so far; no epochs.
  const Session& session() const { return session_; }
  std::size_t pairsRead() const;
  /// Live streams: when the later of the last pair's rover and base epochs had fully arrived.
  std::optional<std::chrono::steady_clock::time_point> lastArrival() const;
  /// The rover's and the base's source (a RINEX reader or a stream: gnss/observation_stream.h).
  std::vector<std::pair<std::string, const gnss::ObservationSource*>> sources() const;
  /// Pairs given an older base epoch because the live base was behind (with its age).
  std::size_t lateBasePairs() const;
  /// After the last next(): the counts, and the session-level errors of readSession (no common
  /// epoch, no valid ephemeris, no common satellite); returns the session without epochs.
  const Session& finish();

 private:
  void checkBasePosition(const gnss::ObservationEpoch& base, bool last = false);
  struct State;
  io::SolveConfig config_;
  SessionReaderOptions options_;
  WarningLog& warnings_;
  Session session_;
  std::unique_ptr<State> state_;
  std::size_t delivered_ = 0;
};

/// Reads and prepares the session of `config`. Throws slipguard::Error (naming the file) when
/// rover and base have no common epoch or no common satellite, when no ephemeris is valid at
/// any epoch, or when the base position is unknown or not on the Earth.
/// `progress` (optional) hears ("epochs", epochs read so far, 0).
Session readSession(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress = {});

}  // namespace slipguard::graph
