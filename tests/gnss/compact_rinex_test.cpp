// Compact RINEX (Hatanaka) and compressed RINEX through RinexObsReader: every reference pair of
// shared/data/hatanaka (CRINEX 1.0 / RINEX 2.11, CRINEX 3.0 / RINEX 3.04, made by RNX2CRX 4.0.7)
// decodes to the observations of its RINEX in every epoch both hold; the same through gzip and
// Unix compress made here; truncated and garbled input is an error with the file and line.
#include "observation_compare.h"
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/compact_rinex_decoder.h"
#include "slipguard/gnss/rinex_input.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <archive.h>
#include <archive_entry.h>

#include <map>
#include <sstream>

namespace slipguard::gnss {
namespace {

struct PairResult {
  std::size_t compactEpochs = 0, plainEpochs = 0, sharedEpochs = 0, values = 0;
  std::string differences;
};

// The epochs both files hold (by time), compared observation by observation.
PairResult comparePair(const std::string& compact, const std::string& plain) {
  PairResult r;
  const auto a = test::readAllEpochs(compact);
  const auto b = test::readAllEpochs(plain);
  r.compactEpochs = a.size();
  r.plainEpochs = b.size();
  std::map<std::int64_t, std::size_t> byTime;  // time in µs since the GPS epoch
  for (std::size_t i = 0; i < b.size(); ++i) byTime[std::llround(b[i].time.toSeconds() * 1e6)] = i;
  std::vector<ObservationEpoch> sharedA, sharedB;
  for (const auto& e : a) {
    const auto it = byTime.find(std::llround(e.time.toSeconds() * 1e6));
    if (it == byTime.end()) continue;
    sharedA.push_back(e);
    sharedB.push_back(b[it->second]);
    for (const auto& s : e.satellites) r.values += s.values.size();
  }
  r.sharedEpochs = sharedA.size();
  r.differences = test::observationDifferences(sharedB, sharedA);
  return r;
}

void writeCompressed(const std::string& from, const std::string& to, int filter) {
  const std::string data = test::readFile(from);
  archive* a = archive_write_new();
  ASSERT_EQ(archive_write_add_filter(a, filter), ARCHIVE_OK) << archive_error_string(a);
  ASSERT_EQ(archive_write_set_format_raw(a), ARCHIVE_OK);
  ASSERT_EQ(archive_write_open_filename(a, to.c_str()), ARCHIVE_OK);
  archive_entry* entry = archive_entry_new();
  archive_entry_set_filetype(entry, AE_IFREG);
  archive_entry_set_size(entry, static_cast<la_int64_t>(data.size()));
  ASSERT_EQ(archive_write_header(a, entry), ARCHIVE_OK);
  ASSERT_EQ(archive_write_data(a, data.data(), data.size()), static_cast<la_ssize_t>(data.size()));
  archive_entry_free(entry);
  archive_write_close(a);
  archive_write_free(a);
}

class CompactRinexPair : public ::testing::TestWithParam<const char*> {};

TEST_P(CompactRinexPair, DecodesToTheObservationsOfItsRinex) {
  const std::string stem = std::string("hatanaka/") + GetParam();
  const bool v3 = stem.find(".crx") == std::string::npos ? false : true;
  SLIPGUARD_REQUIRE_SHARED(compact, stem);
  const std::string plainName = v3 ? stem.substr(0, stem.size() - 4) + ".rnx" : stem.substr(0, stem.size() - 1) + "o";
  SLIPGUARD_REQUIRE_SHARED(plain, plainName);
  const PairResult r = comparePair(compact, plain);
  std::cout << GetParam() << ": " << r.compactEpochs << " epochs decoded, " << r.plainEpochs << " in the RINEX, "
            << r.sharedEpochs << " shared, " << r.values << " observations compared\n";
  EXPECT_EQ(r.differences, "");
  EXPECT_GT(r.sharedEpochs, 0u);
  // The RINEX files are the first part of their CRINEX (measured: every epoch of the RINEX is
  // in the CRINEX, which may hold more).
  EXPECT_EQ(r.sharedEpochs, r.plainEpochs);
  RinexObsReader a(compact), b(plain);
  EXPECT_EQ(a.header().types, b.header().types);
  EXPECT_EQ(a.header().markerName, b.header().markerName);
}

INSTANTIATE_TEST_SUITE_P(Hatanaka, CompactRinexPair,
                         ::testing::Values("delf0010.21d", "npaz3550.21d", "wsra0010.21d", "zegv0010.21d",
                                           "ACOR00ESP_R_20213550000_01D_30S_MO.crx"));

TEST(CompressedRinex, GzipAndUnixCompressReadLikeThePlainFile) {
  SLIPGUARD_REQUIRE_SHARED(compact, "hatanaka/ACOR00ESP_R_20213550000_01D_30S_MO.crx");
  SLIPGUARD_REQUIRE_SHARED(plain, "hatanaka/ACOR00ESP_R_20213550000_01D_30S_MO.rnx");
  const std::string dir = test::scratchDir();
  const std::string copy = dir + "/ACOR.crx";
  test::writeFile(copy, test::readFile(compact));
  ASSERT_EQ(test::runCommand("gzip -k -f '" + copy + "'"), 0);  // ACOR.crx.gz, by gzip itself
  writeCompressed(compact, dir + "/ACOR.crx.Z", ARCHIVE_FILTER_COMPRESS);
  writeCompressed(plain, dir + "/ACOR.rnx.Z", ARCHIVE_FILTER_COMPRESS);
  // Named as nothing in particular: the content decides.
  std::filesystem::rename(dir + "/ACOR.crx.gz", dir + "/acor_gz");
  EXPECT_EQ(io::detectCompression(dir + "/acor_gz"), io::Compression::Gzip);
  EXPECT_EQ(io::detectCompression(dir + "/ACOR.crx.Z"), io::Compression::UnixCompress);
  EXPECT_EQ(io::detectCompression(plain), io::Compression::None);
  for (const std::string& path : {dir + "/acor_gz", dir + "/ACOR.crx.Z", dir + "/ACOR.rnx.Z"}) {
    const PairResult r = comparePair(path, plain);
    EXPECT_EQ(r.differences, "") << path;
    EXPECT_EQ(r.sharedEpochs, r.plainEpochs) << path;
    EXPECT_EQ(r.compactEpochs, test::readAllEpochs(compact).size()) << path;
  }
  RinexInput gz(dir + "/acor_gz");
  EXPECT_TRUE(gz.compactRinex());
  EXPECT_EQ(gz.compression(), io::Compression::Gzip);
}

TEST(CompressedRinex, TruncatedGzipIsAnErrorNamingTheFile) {
  SLIPGUARD_REQUIRE_SHARED(plain, "hatanaka/wsra0010.21o");
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/wsra.21o", test::readFile(plain));
  ASSERT_EQ(test::runCommand("gzip -f '" + dir + "/wsra.21o'"), 0);
  const std::string gz = test::readFile(dir + "/wsra.21o.gz");
  const std::string cut = dir + "/cut.21o.gz";
  test::writeFile(cut, gz.substr(0, gz.size() / 2));
  try {
    RinexObsReader reader(cut);
    for (ObservationEpoch e; reader.next(e);) {
    }
    FAIL() << "a truncated gzip stream read without error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), cut);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();  // libarchive: "truncated gzip input"
  }
}

// The CRINEX text of a reference file, cut or altered, must give an error at the CRINEX line.
std::string crinexText() {
  const std::string path = test::sharedData("hatanaka/wsra0010.21d");
  return path.empty() ? std::string() : test::readFile(path);
}

long lineOf(const std::string& text, std::size_t offset) {
  return 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

TEST(CompactRinexBadInput, TruncatedInsideAnEpochNamesTheLine) {
  const std::string text = crinexText();
  if (text.empty()) GTEST_SKIP() << "shared data hatanaka/wsra0010.21d not found";
  // Cut after the first satellite line of the second epoch (the first lists N satellites: its
  // epoch line, clock line and N data lines, then the second epoch line and clock line).
  const std::size_t data = text.find('\n', text.find("END OF HEADER")) + 1;
  const int n = std::stoi(text.substr(data + 29, 3));
  std::size_t end = data;
  for (int i = 0; i < n + 5; ++i) end = text.find('\n', end) + 1;
  const std::string cut = text.substr(0, end);
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/cut.21d", cut);
  try {
    RinexObsReader reader(dir + "/cut.21d");
    std::size_t epochs = 0;
    for (ObservationEpoch e; reader.next(e);) ++epochs;
    FAIL() << "no error after " << epochs << " epochs";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), dir + "/cut.21d");
    EXPECT_EQ(e.line(), lineOf(cut, cut.size() - 1));  // its last line
    EXPECT_NE(std::string(e.what()).find("ends inside an epoch"), std::string::npos) << e.what();
  }
}

TEST(CompactRinexBadInput, GarbledFieldNamesItsLine) {
  std::string text = crinexText();
  if (text.empty()) GTEST_SKIP() << "shared data hatanaka/wsra0010.21d not found";
  // A letter in the first difference of the first satellite data line (one starting with a
  // digit or a minus) after the first 100 lines of data.
  std::size_t pos = text.find("END OF HEADER");
  for (int i = 0; i < 100; ++i) pos = text.find('\n', pos + 1);
  while (text[pos + 1] != '-' && (text[pos + 1] < '0' || text[pos + 1] > '9')) pos = text.find('\n', pos + 1);
  const std::size_t digit = text.find_first_of("0123456789", pos + 1);
  text[digit] = 'x';
  std::istringstream in(text);
  try {
    CompactRinexDecoder decoder(in, "garbled.21d");
    for (std::string line; decoder.nextLine(line);) {
    }
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "garbled.21d");
    EXPECT_EQ(e.line(), lineOf(text, digit));
  }
}

TEST(CompactRinexBadInput, DifferenceBeforeInitialisationAndBrokenHeader) {
  std::istringstream notCrinex("     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE\n");
  EXPECT_THROW(CompactRinexDecoder(notCrinex, "x.crx"), Error);
  std::istringstream empty("");
  EXPECT_THROW(CompactRinexDecoder(empty, "x.crx"), Error);
  std::string text = crinexText();
  if (text.empty()) GTEST_SKIP() << "shared data hatanaka/wsra0010.21d not found";
  // Drop the first epoch: the second one's differences then have nothing to apply to.
  const std::size_t data = text.find('\n', text.find("END OF HEADER")) + 1;
  const std::size_t second = text.find("\n                ", data);  // the second epoch line (a difference)
  ASSERT_NE(second, std::string::npos);
  const std::string dropped = text.substr(0, data) + text.substr(second + 1);
  std::istringstream in(dropped);
  CompactRinexDecoder decoder(in, "x.21d");
  try {
    for (std::string line; decoder.nextLine(line);) {
    }
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), lineOf(dropped, data));
    EXPECT_NE(std::string(e.what()).find("no earlier epoch"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipguard::gnss
