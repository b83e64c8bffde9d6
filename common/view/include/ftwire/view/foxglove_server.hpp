#pragma once
/// @file A Foxglove WebSocket server (protocol `foxglove.websocket.v1`, Boost.Beast) that can
/// also serve static files over HTTP on the same port (the web page of `ftwire view --web`).
///
/// Publishing never blocks the caller (DDS listener threads): a message is handed to the
/// server's own I/O thread, and a client whose unsent data exceeds its queue limit (slow or
/// dead peer) has frames dropped for it, counted, while the others keep receiving. The last
/// message of every channel is kept and sent to a client when it subscribes (late joiners see
/// the latched scene and plan at once). Bad client messages are answered with a `status`
/// message, never a crash.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ftwire/view/foxglove_protocol.hpp"

namespace ftwire::view {

struct ServerOptions {
  std::string address = "0.0.0.0";  ///< listening address
  std::uint16_t port = 8765;        ///< TCP port; 0 picks a free one (see Server::port())
  std::string name = "ftwire";      ///< server name in `serverInfo`
  /// Non-empty: plain HTTP GETs are answered with files from this folder ("/" is index.html).
  std::string web_root;
  /// Unsent bytes a client may have queued; data frames beyond it are dropped for that client.
  std::size_t client_queue_bytes = std::size_t{4} << 20;
  /// A client that answers no WebSocket ping within this time is disconnected (s).
  double idle_timeout_s = 10.0;
};

/// Counters since start (read from any thread).
struct ServerStats {
  std::uint64_t clients = 0;            ///< WebSocket clients connected now
  std::uint64_t connections = 0;        ///< WebSocket clients accepted in all
  std::uint64_t frames_sent = 0;        ///< message-data frames written to clients
  std::uint64_t frames_dropped = 0;     ///< frames not sent: a client's queue was full, or the server's
  std::uint64_t bad_messages = 0;       ///< client messages answered with a warning or error status
  std::uint64_t http_requests = 0;      ///< plain HTTP requests answered
  std::uint64_t rejected_upgrades = 0;  ///< WebSocket upgrades without the Foxglove subprotocol
};

class Server {
 public:
  /// Binds and starts the I/O thread; throws std::runtime_error with a one-line reason when the
  /// address cannot be bound (port in use, bad address).
  Server(ServerOptions options, std::vector<foxglove::Channel> channels);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The bound port (the chosen one when the options asked for 0).
  std::uint16_t port() const;
  /// Sends `payload` on channel `channel_id` to every subscribed client, stamped `stamp_ns`
  /// (ns since the epoch). Thread-safe; never blocks; unknown channel ids are ignored.
  void publish(std::uint32_t channel_id, std::string payload, std::uint64_t stamp_ns);
  ServerStats stats() const;

  struct Impl;  ///< implementation (src/foxglove_server.cpp); public only for its sessions

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace ftwire::view
