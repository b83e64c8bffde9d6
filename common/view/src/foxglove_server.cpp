#include "ftwire/view/foxglove_server.hpp"

#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ftwire::view {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

/// More messages than this waiting for the I/O thread: publish() drops (the thread is stuck).
constexpr std::int64_t kMaxPendingPosts = 4096;
/// Largest client message accepted (bytes); a larger one closes that connection.
constexpr std::size_t kMaxClientMessage = 64 * 1024;

std::string content_type(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "html") return "text/html; charset=utf-8";
  if (ext == "js" || ext == "mjs") return "text/javascript; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "json") return "application/json";
  if (ext == "png") return "image/png";
  if (ext == "svg") return "image/svg+xml";
  return "application/octet-stream";
}

/// True if the comma-separated Sec-WebSocket-Protocol value offers `wanted`.
bool offers(std::string_view header, std::string_view wanted) {
  std::size_t start = 0;
  while (start <= header.size()) {
    auto end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    auto token = header.substr(start, end - start);
    while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
    while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
    if (token == wanted) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

class WsSession;

struct Server::Impl {
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  ServerOptions options;
  std::map<std::uint32_t, foxglove::Channel> channels;
  std::string advertise_text;
  std::thread thread;
  // I/O thread only:
  std::set<std::shared_ptr<WsSession>> sessions;
  std::map<std::uint32_t, std::pair<std::shared_ptr<const std::string>, std::uint64_t>> last;
  std::uint64_t next_session = 1;
  // Any thread:
  std::atomic<std::int64_t> pending{0};
  std::atomic<std::uint64_t> clients{0}, connections{0}, frames_sent{0}, frames_dropped{0}, bad_messages{0},
      http_requests{0}, rejected_upgrades{0};

  void do_accept();
  void deliver(std::uint32_t channel, const std::shared_ptr<const std::string>& payload, std::uint64_t stamp);
};

/// One WebSocket client: a write queue bounded in bytes, its subscriptions, a read loop.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, Server::Impl* server) : ws_(std::move(socket)), server_(server) {}

  void start(http::request<http::string_body> request) {
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout t{};
    t.handshake_timeout = std::chrono::seconds(10);
    t.idle_timeout =
        std::chrono::milliseconds(static_cast<std::int64_t>(server_->options.idle_timeout_s * 1000));
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, std::string(foxglove::kSubprotocol));
      res.set(http::field::server, "ftwire-view");
    }));
    ws_.read_message_max(kMaxClientMessage);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  /// A data frame for every subscription of this client to `channel` (dropped when the queue is full).
  void send_data(std::uint32_t channel, const std::shared_ptr<const std::string>& payload,
                 std::uint64_t stamp) {
    for (const auto& [sub, ch] : subscriptions_) {
      if (ch != channel) continue;
      if (queued_bytes_ + payload->size() > server_->options.client_queue_bytes) {
        server_->frames_dropped.fetch_add(1);
        continue;
      }
      enqueue(Out{payload, foxglove::message_data_header(sub, stamp), true});
    }
  }

  void close() {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  struct Out {
    std::shared_ptr<const std::string> payload;
    std::array<std::uint8_t, 13> header{};
    bool binary = false;
  };

  void on_accept(beast::error_code ec) {
    if (ec) return;  // handshake failed or timed out: nothing registered yet
    auto self = shared_from_this();
    server_->sessions.insert(self);
    server_->clients.fetch_add(1);
    server_->connections.fetch_add(1);
    send_text(foxglove::server_info(server_->options.name, std::to_string(server_->next_session++)));
    send_text(server_->advertise_text);
    do_read();
  }

  void send_text(std::string text) {
    enqueue(Out{std::make_shared<const std::string>(std::move(text)), {}, false});
  }

  void enqueue(Out out) {
    queued_bytes_ += out.payload->size();
    queue_.push_back(std::move(out));
    write_next();
  }

  void write_next() {
    if (writing_ || queue_.empty() || closed_) return;
    writing_ = true;
    const Out& o = queue_.front();
    ws_.binary(o.binary);
    auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); };
    if (o.binary) {
      const std::array<asio::const_buffer, 2> bufs{asio::buffer(o.header), asio::buffer(*o.payload)};
      ws_.async_write(bufs, std::move(done));
    } else {
      ws_.async_write(asio::buffer(*o.payload), std::move(done));
    }
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (!queue_.empty()) {
      if (queue_.front().binary && !ec) server_->frames_sent.fetch_add(1);
      queued_bytes_ -= queue_.front().payload->size();
      queue_.pop_front();
    }
    if (ec) {
      finish();
      return;
    }
    write_next();
  }

  void do_read() {
    ws_.async_read(buffer_,
                   [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      finish();
      return;
    }
    if (!ws_.got_text()) {
      reply_bad(foxglove::Level::kError,
                "binary client messages are not supported (the server only publishes)");
    } else {
      handle(beast::buffers_to_string(buffer_.data()));
    }
    buffer_.consume(buffer_.size());
    do_read();
  }

  void reply_bad(foxglove::Level level, const std::string& text) {
    server_->bad_messages.fetch_add(1);
    send_text(foxglove::status(level, text));
  }

  void handle(const std::string& text) {
    std::string error;
    const auto op = foxglove::parse_client_message(text, &error);
    if (!op) {
      reply_bad(foxglove::Level::kError, error);
      return;
    }
    switch (op->kind) {
      case foxglove::ClientOp::Kind::kSubscribe:
        for (const auto& [sub, ch] : op->subscribe) {
          if (server_->channels.count(ch) == 0) {
            reply_bad(foxglove::Level::kWarning, "subscribe: no channel " + std::to_string(ch));
          } else if (subscriptions_.count(sub) != 0) {
            reply_bad(foxglove::Level::kWarning,
                      "subscribe: subscription id " + std::to_string(sub) + " in use");
          } else {
            subscriptions_[sub] = ch;
            const auto it = server_->last.find(ch);
            if (it != server_->last.end()) {
              enqueue(Out{it->second.first, foxglove::message_data_header(sub, it->second.second), true});
            }
          }
        }
        break;
      case foxglove::ClientOp::Kind::kUnsubscribe:
        for (const auto sub : op->unsubscribe) {
          if (subscriptions_.erase(sub) == 0) {
            reply_bad(foxglove::Level::kWarning, "unsubscribe: no subscription " + std::to_string(sub));
          }
        }
        break;
      case foxglove::ClientOp::Kind::kUnsupported:
        reply_bad(foxglove::Level::kWarning, "unsupported op '" + op->op + "' (the server only publishes)");
        break;
    }
  }

  void finish() {
    if (closed_) return;
    closed_ = true;
    close();
    if (server_->sessions.erase(shared_from_this()) > 0) server_->clients.fetch_sub(1);
  }

  websocket::stream<beast::tcp_stream> ws_;
  Server::Impl* server_;  // outlives every session: the I/O thread stops before it goes
  beast::flat_buffer buffer_;
  std::deque<Out> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false;
  bool closed_ = false;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id → channel id
};

/// One plain HTTP connection: a static file, or the upgrade to a WebSocket session.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Server::Impl* server) : stream_(std::move(socket)), server_(server) {}

  void start() {
    stream_.expires_after(std::chrono::seconds(15));
    http::async_read(stream_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) return;
    if (websocket::is_upgrade(request_)) {
      const auto offered = request_[http::field::sec_websocket_protocol];
      if (!offers(std::string_view(offered.data(), offered.size()), foxglove::kSubprotocol)) {
        server_->rejected_upgrades.fetch_add(1);
        respond(http::status::bad_request, "text/plain",
                "WebSocket clients must offer the subprotocol " + std::string(foxglove::kSubprotocol) + "\n");
        return;
      }
      std::make_shared<WsSession>(stream_.release_socket(), server_)->start(std::move(request_));
      return;
    }
    server_->http_requests.fetch_add(1);
    serve_file();
  }

  void serve_file() {
    if (server_->options.web_root.empty()) {
      respond(http::status::not_found, "text/plain",
              "this port speaks the Foxglove WebSocket protocol (" + std::string(foxglove::kSubprotocol) +
                  "); open it in Foxglove Studio\n");
      return;
    }
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      respond(http::status::method_not_allowed, "text/plain", "only GET\n");
      return;
    }
    std::string target(request_.target());
    target = target.substr(0, target.find_first_of("?#"));
    if (target.empty() || target.front() != '/' || target.find("..") != std::string::npos) {
      respond(http::status::bad_request, "text/plain", "bad path\n");
      return;
    }
    if (target.back() == '/') target += "index.html";
    const std::string path = server_->options.web_root + target;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      respond(http::status::not_found, "text/plain", "not found: " + target + "\n");
      return;
    }
    std::ostringstream body;
    body << in.rdbuf();
    respond(http::status::ok, content_type(path), body.str());
  }

  void respond(http::status status, const std::string& type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, request_.version());
    res->set(http::field::server, "ftwire-view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    });
  }

  beast::tcp_stream stream_;
  Server::Impl* server_;  // outlives every session: the I/O thread stops before it goes
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

void Server::Impl::do_accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), this)->start();
    do_accept();
  });
}

void Server::Impl::deliver(std::uint32_t channel, const std::shared_ptr<const std::string>& payload,
                           std::uint64_t stamp) {
  last[channel] = {payload, stamp};
  for (const auto& s : sessions) s->send_data(channel, payload, stamp);
}

Server::Server(ServerOptions options, std::vector<foxglove::Channel> channels)
    : impl_(std::make_shared<Impl>()) {
  impl_->options = std::move(options);
  impl_->advertise_text = foxglove::advertise(channels);
  for (auto& c : channels) impl_->channels[c.id] = std::move(c);
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.address, ec);
  if (ec) throw std::runtime_error("bad listening address '" + impl_->options.address + "': " + ec.message());
  const tcp::endpoint endpoint(address, impl_->options.port);
  auto& acc = impl_->acceptor;
  if (acc.open(endpoint.protocol(), ec); !ec) acc.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acc.bind(endpoint, ec);
  if (!ec) acc.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + impl_->options.address + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  }
  impl_->do_accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->ioc.run(); });
}

Server::~Server() {
  auto closed = std::make_shared<std::promise<void>>();
  auto done = closed->get_future();
  asio::post(impl_->ioc, [impl = impl_.get(), closed] {
    beast::error_code ec;
    impl->acceptor.close(ec);
    for (const auto& s : impl->sessions) s->close();
    impl->sessions.clear();
    closed->set_value();
  });
  done.wait_for(std::chrono::seconds(2));
  impl_->ioc.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t Server::port() const {
  beast::error_code ec;
  const auto ep = impl_->acceptor.local_endpoint(ec);
  return ec ? 0 : ep.port();
}

void Server::publish(std::uint32_t channel_id, std::string payload, std::uint64_t stamp_ns) {
  if (impl_->channels.count(channel_id) == 0) return;
  if (impl_->pending.fetch_add(1) >= kMaxPendingPosts) {
    impl_->pending.fetch_sub(1);
    impl_->frames_dropped.fetch_add(1);
    return;
  }
  auto p = std::make_shared<const std::string>(std::move(payload));
  asio::post(impl_->ioc, [impl = impl_.get(), channel_id, p, stamp_ns] {
    impl->pending.fetch_sub(1);
    impl->deliver(channel_id, p, stamp_ns);
  });
}

ServerStats Server::stats() const {
  ServerStats s;
  s.clients = impl_->clients.load();
  s.connections = impl_->connections.load();
  s.frames_sent = impl_->frames_sent.load();
  s.frames_dropped = impl_->frames_dropped.load();
  s.bad_messages = impl_->bad_messages.load();
  s.http_requests = impl_->http_requests.load();
  s.rejected_upgrades = impl_->rejected_upgrades.load();
  return s;
}

}  // namespace ftwire::view
