#pragma once
// SIGINT / SIGTERM ask a live run to stop: the readers of live streams then end as a file does,
// and the run writes its summary as at any end.
namespace slipguard::io {

/// Installs the handlers (once; later calls do nothing).
void installStopSignals();
bool stopRequested();
/// For tests: as if a signal had come (true) or not.
void setStopRequested(bool stop);

}  // namespace slipguard::io
