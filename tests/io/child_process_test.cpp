// Child processes of the campaign runners: how a child ended (exit code or signal, described for
// status), its output in a log, and a program that cannot be started named in the error.
#include "slipguard/io/child_process.h"

#include "slipguard/core/error.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <csignal>

using namespace slipguard;

TEST(ChildProcess, ExitCodeSignalAndLog) {
  const std::string dir = test::scratchDir();
  const io::ChildExit ok = io::waitChild(io::startChild({"sh", "-c", "echo out; echo err >&2"}, {dir + "/log", true}));
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(ok.describe(), "exit code 0");
  EXPECT_EQ(test::readFile(dir + "/log"), "out\nerr\n");

  const io::ChildExit three = io::waitChild(io::startChild({"sh", "-c", "exit 3"}, {}));
  EXPECT_FALSE(three.ok());
  EXPECT_EQ(three.exitCode, 3);
  EXPECT_EQ(three.describe(), "exit code 3");

  const io::ChildExit killed = io::waitChild(io::startChild({"sh", "-c", "kill -TERM $$"}, {}));
  EXPECT_FALSE(killed.ok());
  EXPECT_EQ(killed.signal, SIGTERM);
  EXPECT_EQ(killed.describe(), "killed by signal 15 (Terminated)");
}

TEST(ChildProcess, MissingProgramOrLogFolderIsAnError) {
  const std::string dir = test::scratchDir();
  try {
    io::startChild({dir + "/no-such-program"}, {});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start " + dir + "/no-such-program: No such file or directory"), std::string::npos)
        << e.what();
  }
  try {
    io::startChild({"true"}, {dir + "/missing/folder/log", true});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(output to " + dir + "/missing/folder/log)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(io::currentExecutable().empty());
}
