#pragma once
// RTKLIB's str2str (Debian package rtklib) as an independent RTCM 3 encoder for the tests.
#include "test_support.h"

#include <string>

namespace slipguard::test {

inline bool haveStr2str() { return runCommand("command -v str2str") == 0; }

/// Runs `str2str -in IN -out file://OUT#rtcm3 -msg MESSAGES EXTRA` in `dir`. str2str does not stop
/// at the end of a file input, so it runs in the background until its output has stopped
/// growing for a second (at most 60 s), then is ended by its own process id.
inline void str2strToRtcm3(const std::string& in, const std::string& out, const std::string& messages,
                           const std::string& dir, const std::string& extra = "") {
  writeFile(dir + "/str2str.sh",
            "str2str -in '" + in + "' -out 'file://" + out + "#rtcm3' -msg '" + messages + "' " + extra + " &\n"
            "pid=$!; prev=-1\n"
            "for i in $(seq 1 120); do\n"
            "  sleep 0.5; s=$(stat -c %s '" + out + "' 2>/dev/null || echo 0)\n"
            "  if [ \"$s\" -gt 0 ] && [ \"$s\" = \"$prev\" ]; then break; fi; prev=$s\n"
            "done\n"
            "kill $pid; wait $pid; true\n");
  runCommand("cd '" + dir + "' && bash str2str.sh");
}

}  // namespace slipguard::test
