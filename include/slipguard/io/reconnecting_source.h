#pragma once
// A byte source that stays open: a live stream (TCP, NTRIP, serial) lost, refused or silent
// for idleTimeoutS is opened again after a back-off that doubles from firstDelayS up to
// maxDelayS and starts over once data flows. Files and standard input end (Closed) at their
// end. A fatal refusal (io/byte_source.h: no such mountpoint, wrong password) is thrown, at
// the first connection as at any later one.
#include "slipguard/io/byte_source.h"

#include <chrono>
#include <functional>

namespace slipguard::io {

struct ReconnectOptions {
  double firstDelayS = 0.5;
  double maxDelayS = 8.0;
  double idleTimeoutS = 10.0;  // a live stream without a byte this long is reopened
};

class ReconnectingSource {
 public:
  using Clock = std::chrono::steady_clock;
  ReconnectingSource(StreamUri uri, ByteSourceOptions options = {}, ReconnectOptions reconnect = {});

  /// As ByteSource::read; a live stream never returns Closed (it is reopened meanwhile).
  ByteSource::Status read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS);
  /// Told of each connection, loss and failed attempt (a line for the user).
  void onEvent(std::function<void(const std::string&)> f) { onEvent_ = std::move(f); }

  const StreamUri& uri() const { return uri_; }
  bool connected() const { return source_ != nullptr; }
  std::size_t connections() const { return connections_; }
  std::size_t losses() const { return losses_; }
  std::size_t failedAttempts() const { return failed_; }

 private:
  void lose(const std::string& why);
  void event(const std::string& what) {
    if (onEvent_) onEvent_(what);
  }

  StreamUri uri_;
  ByteSourceOptions options_;
  ReconnectOptions reconnect_;
  std::unique_ptr<ByteSource> source_;
  Clock::time_point nextAttempt_{}, lastData_{};
  double delay_;
  std::size_t connections_ = 0, losses_ = 0, failed_ = 0;
  std::string lastFailure_;
  std::function<void(const std::string&)> onEvent_;
};

}  // namespace slipguard::io
