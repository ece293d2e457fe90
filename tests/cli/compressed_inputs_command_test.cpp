// The commands that read RINEX take it compressed, whatever the file's name: `spp` on a gzipped
// rover and a Unix-compressed (.Z) navigation file, `inject-slips` on a gzipped input, each gives
// what the plain files give.
#include "test_support.h"

#include <archive.h>
#include <archive_entry.h>
#include <gtest/gtest.h>

#include <sstream>

using namespace slipguard;

namespace {

// `from` compressed with Unix compress (LZW) into `to`, through libarchive's writer.
bool writeUnixCompress(const std::string& from, const std::string& to) {
  const std::string data = test::readFile(from);
  archive* a = archive_write_new();
  bool ok = archive_write_add_filter(a, ARCHIVE_FILTER_COMPRESS) == ARCHIVE_OK &&
            archive_write_set_format_raw(a) == ARCHIVE_OK && archive_write_open_filename(a, to.c_str()) == ARCHIVE_OK;
  if (ok) {
    archive_entry* entry = archive_entry_new();
    archive_entry_set_filetype(entry, AE_IFREG);
    archive_entry_set_size(entry, static_cast<la_int64_t>(data.size()));
    ok = archive_write_header(a, entry) == ARCHIVE_OK &&
         archive_write_data(a, data.data(), data.size()) == static_cast<la_ssize_t>(data.size());
    archive_entry_free(entry);
    ok = archive_write_close(a) == ARCHIVE_OK && ok;
  }
  archive_write_free(a);
  return ok;
}

std::string withoutLinesStarting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

TEST(CompressedInputs, SppOnGzipRoverAndCompressNav) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string out = test::scratchDir();
  test::writeFile(out + "/rover", test::readFile(dir + "/rover.obs"));
  ASSERT_EQ(test::runCommand("gzip -f '" + out + "/rover'"), 0);
  std::filesystem::rename(out + "/rover.gz", out + "/rover.obs");  // a gzip file under a plain name
  ASSERT_TRUE(writeUnixCompress(dir + "/base.nav", out + "/base.nav.Z"));
  std::string log;
  const std::string options = " --systems G,E,C --elevation-mask 15";
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " spp " + dir + "/rover.obs " + dir + "/base.nav -o " + out +
                                 "/plain.pos" + options, &log), 0) << log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " spp " + out + "/rover.obs " + out + "/base.nav.Z -o " + out +
                                 "/compressed.pos" + options, &log), 0) << log;
  EXPECT_NE(log.find("301 epochs, 301 solved"), std::string::npos) << log;
  const std::string plain = test::readFile(out + "/plain.pos");
  ASSERT_FALSE(plain.empty());
  EXPECT_EQ(withoutLinesStarting(plain, "% inp file"), withoutLinesStarting(test::readFile(out + "/compressed.pos"), "% inp file"));
}

TEST(CompressedInputs, InjectSlipsOnAGzipInput) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  const std::string out = test::scratchDir();
  test::writeFile(out + "/rover.obs", test::readFile(rover));
  ASSERT_EQ(test::runCommand("gzip -k -f '" + out + "/rover.obs'"), 0);
  std::string log;
  const std::string how = " --random 5 --seed 3";
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " inject-slips " + out + "/rover.obs " + out + "/a.obs --truth-out " +
                                 out + "/a.csv" + how, &log), 0) << log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " inject-slips " + out + "/rover.obs.gz " + out +
                                 "/b.obs --truth-out " + out + "/b.csv" + how, &log), 0) << log;
  const std::string a = test::readFile(out + "/a.obs");
  ASSERT_FALSE(a.empty());
  // The same file but for the header's PGM / RUN BY / DATE, the wall-clock time of each run (two
  // runs may straddle a second).
  const std::string runLine = "slipguard inject";
  EXPECT_NE(a.find(runLine), std::string::npos);
  EXPECT_EQ(withoutLinesStarting(a, runLine), withoutLinesStarting(test::readFile(out + "/b.obs"), runLine));
  EXPECT_EQ(test::readFile(out + "/a.csv"), test::readFile(out + "/b.csv"));
}
