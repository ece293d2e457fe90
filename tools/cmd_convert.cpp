// `slipguard convert FORMAT INPUT -o DIR`: the real IMU formats of ../shared/data -> imu.csv +
// cluster.yaml in the DESIGN.md formats (imu/log_converters.h); `ubx-rinex`: a u-blox UBX log
// -> RINEX 3.04 observation + navigation files (gnss/ubx_reader.h).
#include "command_registry.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/gnss/ubx_reader.h"
#include "slipguard/imu/log_converters.h"
#include "slipguard/io/atomic_file.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace {
using namespace slipguard;

struct ConvertOptions {
  std::string format, input, outputDir, tag, positions, start = "0";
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

void run(const ConvertOptions& o) {
  if (o.format == "ubx-rinex") return runUbxRinex(o);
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
                                                 "or a u-blox UBX log into RINEX 3.04 obs + nav (ubx-rinex)");
  cmd->add_option("format", o->format, "mpu6050 | mimu4444 | longmont | ubx-rinex")
      ->required()
      ->check(CLI::IsMember({"mpu6050", "mimu4444", "longmont", "ubx-rinex"}));
  cmd->add_option("input", o->input, "input file (CSV, data.bin, or a UBX log with RXM-RAWX and RXM-SFRBX)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outputDir, "output folder")->required();
  cmd->add_option("--start-gpst", o->start, "GPST of the first sample, s since 1980-01-06 (mpu6050, mimu4444: no absolute time in the file)");
  cmd->add_option("--tag", o->tag, "RTKLIB time-tag file (longmont; default INPUT.tag)");
  cmd->add_option("--positions", o->positions, "IMU_positions.csv (mimu4444; default: beside the exp_N folder)");
  cmd->callback([o] { run(*o); });
}

const bool registered = slipguard::cli::registerCommand("convert", setupConvert);

}  // namespace
