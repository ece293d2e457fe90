#pragma once
// Helpers shared by the test suites: where the shared data and the slipguard binary are, a
// scratch folder per test, and running the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace slipguard::test {

/// ../shared/data beside the clone, or $SLIPGUARD_SHARED_DATA when set.
inline std::string sharedDataDir() {
  if (const char* env = std::getenv("SLIPGUARD_SHARED_DATA")) return env;
  return SLIPGUARD_SHARED_DATA_DIR;
}

/// Path of a shared data folder or file, or "" when it is absent.
inline std::string sharedData(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(sharedDataDir()) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

inline std::string sourceDir() { return SLIPGUARD_SOURCE_DIR; }
inline std::string slipguardBinary() { return SLIPGUARD_BINARY; }

/// `command` run with the plot scripts of the source tree under test, whatever the build folder
/// (it need not be <source>/build): sets SLIPGUARD_TOOLS_DIR, read by tools/plot_script.h,
/// unless the environment already sets it.
inline std::string withSourcePlotScripts(const std::string& command) {
  return "SLIPGUARD_TOOLS_DIR=\"${SLIPGUARD_TOOLS_DIR:-" + sourceDir() + "/tools}\" " + command;
}

/// A fresh empty folder under the system temp dir, named after the running test.
inline std::string scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "slipguard_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs a shell command, returns its exit code; stdout+stderr go to `output` if given.
inline int runCommand(const std::string& command, std::string* output = nullptr) {
  const std::string log = std::filesystem::temp_directory_path() / ("slipguard_cmd_" + std::to_string(::getpid()) + ".log");
  const int status = std::system((command + " >" + log + " 2>&1").c_str());
  if (output) *output = readFile(log);
  std::filesystem::remove(log);
  return WEXITSTATUS(status);
}

/// A figure that README.md quotes, measured by the calling test: printed, and asserted within
/// `relTolerance` of the quoted value (a margin for platform noise, so that a regression that
/// makes it 20 % worse fails, and a change that improves it is noticed and the README updated).
inline void expectReadmeFigure(const std::string& what, double measured, double quoted, double relTolerance) {
  std::cout << "README figure: " << what << " = " << measured << " (README: " << quoted << ")\n";
  EXPECT_LE(std::abs(measured / quoted - 1.0), relTolerance)
      << what << ": measured " << measured << ", README says " << quoted << " (tolerance " << 100 * relTolerance << " %)";
}

/// RTKLIB's rnx2rtkp (Debian package rtklib) is on PATH: the tests that compare with it run.
/// The first number after "key": in a JSON text (evaluate's output); a test failure when absent.
inline double jsonNumber(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": ([-0-9.e+]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no '" << key << "' in " << json;
    return -1.0;
  }
  return std::stod(m[1]);
}

inline bool haveRnx2rtkp() { return runCommand("command -v rnx2rtkp") == 0; }

}  // namespace slipguard::test

/// Skips the current test with a clear message when a ../shared/data entry is absent.
#define SLIPGUARD_REQUIRE_SHARED(var, relative)                                                      \
  const std::string var = ::slipguard::test::sharedData(relative);                                  \
  if (var.empty()) GTEST_SKIP() << "shared data '" << relative << "' not found under "              \
                                << ::slipguard::test::sharedDataDir() << " (set SLIPGUARD_SHARED_DATA)"
