#pragma once
// The solution as it is made, to any number of TCP clients: `output: [tcp://[HOST]:PORT]` in a
// solve configuration (HOST: the address to listen on, every interface when left out). Each
// epoch goes out as NMEA GGA + RMC (io/solution_export.h; checksums, CR LF) or as a
// solution.pos line (output_format: pos). Clients connect and leave at any time: a new one gets
// the epochs from its connection on; one that cannot keep up (its socket buffer full) or left is
// dropped, never waited for.
#include "slipguard/io/pos_file.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

/// A listening TCP socket that sends every line to every client connected.
class TcpBroadcastServer {
 public:
  /// Listens on `uri` (tcp://[HOST]:PORT; port 0 takes a free one). Throws slipguard::Error.
  explicit TcpBroadcastServer(const std::string& uri);
  ~TcpBroadcastServer();
  TcpBroadcastServer(const TcpBroadcastServer&) = delete;
  TcpBroadcastServer& operator=(const TcpBroadcastServer&) = delete;

  /// Takes new clients, then sends `text` to each (without blocking).
  void send(const std::string& text);
  std::size_t clients() const { return clients_.size(); }
  int port() const { return port_; }

 private:
  void accept();
  int listener_ = -1;
  int port_ = 0;
  std::vector<int> clients_;
};

class LiveOutput {
 public:
  LiveOutput(const std::vector<std::string>& uris, const std::string& format);
  /// One epoch to every server.
  void write(const PosRecord& record);
  const std::vector<std::unique_ptr<TcpBroadcastServer>>& servers() const { return servers_; }

 private:
  std::vector<std::unique_ptr<TcpBroadcastServer>> servers_;
  bool nmea_;
  std::optional<PosRecord> previous_;
};

}  // namespace slipguard::io
