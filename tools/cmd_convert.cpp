// `slipguard convert FORMAT INPUT -o DIR`: the real IMU formats of ../shared/data -> imu.csv +
// cluster.yaml in the DESIGN.md formats (imu/log_converters.h); `ubx-rinex`: a u-blox UBX log
// -> RINEX 3.04 observation + navigation files (gnss/ubx_reader.h); `rinex-rtcm3`: a RINEX
// observation file (and optionally a navigation file) -> an RTCM 3 stream of 1005 (the header's
// approximate position), 1033 (its antenna and receiver types), the ephemerides (1019 GPS,
// 1020 GLONASS, 1042 BeiDou, 1044 QZSS, 1045 / 1046 Galileo F/NAV, I/NAV; gnss/rtcm3_ephemeris.h)
// and MSM7 per epoch (gnss/rtcm3_encoder.h).
#include "command_registry.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/gnss/rtcm3_antenna.h"
#include "slipguard/gnss/rtcm3_encoder.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/ubx_reader.h"
#include "slipguard/imu/log_converters.h"
#include "slipguard/io/atomic_file.h"

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

namespace {
using namespace slipguard;

struct ConvertOptions {
  std::string format, input, nav, outputDir, tag, positions, start = "0";
};

// UBX -> DIR/<stem>.obs + DIR/<stem>.nav. Both go through temporary files and are renamed only
// when both are complete.
void runUbxRinex(const ConvertOptions& o) {
  WarningLog warnings;
  gnss::UbxLog log = gnss::readUbxFile(o.input, &warnings);
  if (log.epochs.empty()) throw Error("no RXM-RAWX epochs in the log (is RXM-RAWX output enabled?)", o.input);
  io::ensureDirectory(o.outputDir);
  const std::string stem = std::filesystem::path(o.input).stem().string();
  const std::string obsPath = o.outputDir + "/" + stem + ".obs", navPath = o.outputDir + "/" + stem + ".nav";
  log.header.markerName = stem;
  io::AtomicFile nav(navPath);
  gnss::writeRinexNav3(nav.stream(), log.nav);
  gnss::RinexObsWriter obs(obsPath, log.header);
  for (const auto& epoch : log.epochs) obs.write(epoch);
  obs.close();
  nav.commit();
  std::size_t gps = 0, galileo = 0;
  for (const auto& e : log.nav.kepler) (e.sat.system == gnss::GnssSystem::Gps ? gps : galileo)++;
  std::cout << "UBX: " << log.stream.frames << " frames, " << log.stream.badChecksums << " checksum errors, "
            << log.stream.skippedBytes << " bytes outside UBX frames; " << log.counts.sfrbx << " RXM-SFRBX of which "
            << log.counts.sfrbxSkipped << " not decoded (GLONASS, BeiDou, SBAS, CNAV: take those from a nav file)\n";
  std::cout << "wrote " << obsPath << " (" << log.epochs.size() << " epochs) and " << navPath << " (" << gps
            << " GPS, " << galileo << " Galileo ephemerides)\n";
  if (warnings.total()) std::cout << warnings.summary() << "\n";
}

// RINEX obs [+ nav] -> one RTCM 3 file: 1005 and the ephemerides first, then the MSM7 of each
// epoch. GLONASS channels the obs header lacks are taken from the nav file's records.
void runRinexRtcm3(const ConvertOptions& o) {
  gnss::RinexObsReader reader(o.input);
  const gnss::ObservationHeader& header = reader.header();
  io::AtomicFile out(o.outputDir);
  std::size_t messages = 0, bytes = 0, epochs = 0;
  const auto put = [&](const std::vector<std::uint8_t>& message) {
    const auto frame = gnss::makeRtcm3Frame(message);
    out.stream().write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size()));
    ++messages;
    bytes += frame.size();
  };
  if (header.approxPosition.norm() > 0.0) {
    gnss::Rtcm3BasePosition base;
    base.ecef = header.approxPosition;
    put(gnss::encodeRtcm3BasePosition(base, false));
  }
  if (!header.antennaType.empty() || !header.receiverType.empty()) {
    gnss::Rtcm3AntennaDescriptor antenna;
    antenna.antenna = header.antennaType;  // the header keeps no serial numbers or firmware version
    antenna.receiverType = header.receiverType;
    put(gnss::encodeRtcm3AntennaDescriptor(antenna));
  }
  std::map<int, int> channels = header.glonassChannels;
  std::map<char, std::size_t> sent;
  std::size_t notSent = 0;
  if (!o.nav.empty()) {
    const gnss::NavigationData nav = gnss::readRinexNav(o.nav);
    const auto send = [&](const std::vector<std::uint8_t>& message, char system, const std::string& problem) {
      if (message.empty()) {
        if (notSent++ < 5) std::cerr << "ephemeris not sent: " << problem << "\n";
        return;
      }
      put(message);
      ++sent[system];
    };
    std::string problem;
    for (const auto& e : nav.kepler) send(gnss::encodeRtcm3KeplerEphemeris(e, &problem), e.sat.systemChar(), problem);
    for (const auto& g : nav.glonass) {
      send(gnss::encodeRtcm3GlonassEphemeris(g, &problem), 'R', problem);
      channels.emplace(g.sat.prn, g.frequencyChannel);  // the header's GLONASS SLOT / FRQ # first
    }
  }
  gnss::Rtcm3MsmEncoder encoder(0, channels);
  for (gnss::ObservationEpoch epoch; reader.next(epoch);) {
    for (const auto& m : encoder.encode(epoch)) put(m);
    ++epochs;
  }
  out.commit();
  std::cout << "wrote " << o.outputDir << ": " << messages << " RTCM 3 messages (" << bytes << " bytes): " << epochs
            << " epochs of MSM7, ephemerides";
  for (const auto& [system, n] : sent) std::cout << " " << system << " " << n;
  std::cout << " (" << notSent << " not sendable)"
            << (header.approxPosition.norm() > 0.0 ? ", 1005" : "")
            << (!header.antennaType.empty() || !header.receiverType.empty() ? ", 1033" : "") << "; values not sent " << encoder.dropped()
            << " (no MSM signal ID, no GLONASS channel, out of range)\n";
}

void run(const ConvertOptions& o) {
  if (o.format == "ubx-rinex") return runUbxRinex(o);
  if (o.format == "rinex-rtcm3") return runRinexRtcm3(o);
  WarningLog warnings;
  const GpsTime start = GpsTime::parse(o.start);
  imu::ConvertedLog log;
  if (o.format == "mpu6050") {
    log = imu::convertMpu6050Csv(o.input, start, warnings);
  } else if (o.format == "mimu4444") {
    log = imu::convertMimu4444(o.input, start, warnings, o.positions);
  } else {
    const std::string tag = o.tag.empty() ? o.input + ".tag" : o.tag;
    log = imu::convertLongmontImu(o.input, tag, warnings);
  }
  imu::writeConvertedLog(o.outputDir, log, o.input);
  for (const std::string& n : log.notes) std::cout << n << "\n";
  std::cout << "wrote " << o.outputDir << "/imu.csv (" << log.samples.size() << " rows) and " << o.outputDir << "/cluster.yaml\n";
  if (warnings.total()) std::cout << warnings.summary() << "\n";
}

void setupConvert(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a real IMU recording into the IMU cluster log + cluster.yaml, "
                                                 "or a u-blox UBX log into RINEX 3.04 obs + nav (ubx-rinex), "
                                                 "or RINEX obs [+ nav] into RTCM 3 MSM7 + ephemerides + 1005 (rinex-rtcm3)");
  cmd->add_option("format", o->format, "mpu6050 | mimu4444 | longmont | ubx-rinex | rinex-rtcm3")
      ->required()
      ->check(CLI::IsMember({"mpu6050", "mimu4444", "longmont", "ubx-rinex", "rinex-rtcm3"}));
  cmd->add_option("input", o->input, "input file (CSV, data.bin, a UBX log with RXM-RAWX and RXM-SFRBX, or RINEX obs)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("nav", o->nav, "RINEX navigation file (rinex-rtcm3: its ephemerides become 1019/1020/1042/1044/1045/1046)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outputDir, "output folder (rinex-rtcm3: the .rtcm3 file)")->required();
  cmd->add_option("--start-gpst", o->start, "GPST of the first sample, s since 1980-01-06 (mpu6050, mimu4444: no absolute time in the file)");
  cmd->add_option("--tag", o->tag, "RTKLIB time-tag file (longmont; default INPUT.tag)");
  cmd->add_option("--positions", o->positions, "IMU_positions.csv (mimu4444; default: beside the exp_N folder)");
  cmd->callback([o] { run(*o); });
}

const bool registered = slipguard::cli::registerCommand("convert", setupConvert);

}  // namespace
