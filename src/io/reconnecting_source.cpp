#include "slipguard/io/reconnecting_source.h"

#include <algorithm>
#include <thread>

namespace slipguard::io {
namespace {

ReconnectingSource::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<ReconnectingSource::Clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

ReconnectingSource::ReconnectingSource(StreamUri uri, ByteSourceOptions options, ReconnectOptions reconnect)
    : uri_(std::move(uri)), options_(std::move(options)), reconnect_(reconnect), delay_(reconnect.firstDelayS) {}

void ReconnectingSource::lose(const std::string& why) {
  source_.reset();
  ++losses_;
  nextAttempt_ = Clock::now() + seconds(delay_);
  event(why + "; reconnecting in " + std::to_string(delay_).substr(0, 4) + " s");
  delay_ = std::min(2 * delay_, reconnect_.maxDelayS);
}

ByteSource::Status ReconnectingSource::read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS) {
  const auto until = Clock::now() + seconds(timeoutS);
  if (!source_) {
    if (Clock::now() < nextAttempt_) {
      std::this_thread::sleep_until(std::min(until, nextAttempt_));
      return ByteSource::Status::Timeout;
    }
    try {
      source_ = openByteSource(uri_, options_);
    } catch (const StreamError& e) {
      if (e.fatal() || !uri_.live()) throw;
      ++failed_;
      if (e.message() != lastFailure_) event(e.message() + "; retrying");
      lastFailure_ = e.message();
      nextAttempt_ = Clock::now() + seconds(delay_);
      delay_ = std::min(2 * delay_, reconnect_.maxDelayS);
      return ByteSource::Status::Timeout;
    }
    ++connections_;
    lastFailure_.clear();
    lastData_ = Clock::now();
    if (uri_.live() && connections_ > 1) event("connected again");
  }
  const double left = std::max(0.0, std::chrono::duration<double>(until - Clock::now()).count());
  const ByteSource::Status s = source_->read(out, max, left);
  if (s == ByteSource::Status::Data) {
    lastData_ = Clock::now();
    delay_ = reconnect_.firstDelayS;
    return s;
  }
  if (!uri_.live()) return s;
  if (s == ByteSource::Status::Closed) lose("connection closed");
  else if (Clock::now() - lastData_ > seconds(reconnect_.idleTimeoutS))
    lose("no data for " + std::to_string(static_cast<int>(reconnect_.idleTimeoutS)) + " s");
  return ByteSource::Status::Timeout;
}

}  // namespace slipguard::io
