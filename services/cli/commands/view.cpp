/// `ftwire view`: the live view. --foxglove serves the Foxglove WebSocket protocol (open
/// ws://host:8765 in Foxglove Studio); --web serves the 3-D page (http://host:8080/) and its
/// data on the same port. Both subscribe to the DDS topics of one domain (common/view).
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "command_registry.hpp"
#include "dds_options.hpp"
#include "ftwire/process/child_process.hpp"
#include "ftwire/view/live_view.hpp"

namespace ftwire::cli {
namespace {

struct ViewOptions {
  DdsOptions dds;
  bool foxglove = false;
  bool web = false;
  int port = -1;  // -1: the mode's default (8765 Foxglove, 8080 web)
  int web_port = 8080;
  std::string address = "0.0.0.0";
  std::string web_root;
  double max_rate_hz = 60.0;
  double client_buffer_kib = 4096;
  double duration_s = 0;  // 0: until SIGINT/SIGTERM
};

/// The page's folder: --web-root, else bin/../share/ftwire/web (build and install trees alike).
std::string find_web_root(const ViewOptions& o) {
  namespace fs = std::filesystem;
  const fs::path root = o.web_root.empty() ? fs::path(process::executable_dir()) / ".." / "share/ftwire/web"
                                           : fs::path(o.web_root);
  if (!fs::exists(root / "index.html")) {
    throw std::runtime_error("no live-view page in " + root.string() +
                             " (index.html missing; pass --web-root)");
  }
  if (!fs::exists(root / "vendor/three.module.js")) {
    throw std::runtime_error(
        "three.js missing in " + (root / "vendor").string() +
        ": the build fetches it with npm (reachable registry needed; delete build/…/npm to "
        "retry) or pass --web-root");
  }
  return fs::canonical(root).string();
}

int run_view(const ViewOptions& o) {
  const bool foxglove = o.foxglove || !o.web;
  // Block the stop signals before any thread starts, so only sigtimedwait below sees them.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);

  view::ServerOptions base;
  base.address = o.address;
  base.client_queue_bytes = static_cast<std::size_t>(o.client_buffer_kib * 1024);
  std::unique_ptr<view::Server> fox;
  std::unique_ptr<view::Server> web;
  try {
    if (foxglove) {
      auto so = base;
      so.port = static_cast<std::uint16_t>(o.port >= 0 ? o.port : 8765);
      so.name = "ftwire (DDS domain " + std::to_string(o.dds.domain) + ")";
      fox = std::make_unique<view::Server>(so, view::LiveView::channels());
    }
    if (o.web) {
      auto so = base;
      so.port = static_cast<std::uint16_t>(o.foxglove || o.port < 0 ? o.web_port : o.port);
      so.name = "ftwire page (DDS domain " + std::to_string(o.dds.domain) + ")";
      so.web_root = find_web_root(o);
      web = std::make_unique<view::Server>(so, view::LiveView::channels());
    }
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "ftwire view: %s\n", e.what());
    return 2;
  }
  auto participant = o.dds.make_participant("ftwire-view");
  view::LiveViewOptions lo;
  lo.max_rate_hz = o.max_rate_hz;
  std::unique_ptr<view::LiveView> fox_view =
      fox ? std::make_unique<view::LiveView>(participant, *fox, lo) : nullptr;
  std::unique_ptr<view::LiveView> web_view =
      web ? std::make_unique<view::LiveView>(participant, *web, lo) : nullptr;
  const std::string shown = o.address == "0.0.0.0" ? "localhost" : o.address;
  if (fox) {
    std::printf(
        "ftwire view: Foxglove WebSocket on ws://%s:%u (Foxglove Studio: Open connection → Foxglove "
        "WebSocket), DDS domain %d\n",
        shown.c_str(), fox->port(), o.dds.domain);
  }
  if (web)
    std::printf("ftwire view: web page on http://%s:%u/, DDS domain %d\n", shown.c_str(), web->port(),
                o.dds.domain);
  std::fflush(stdout);

  timespec wait{};
  wait.tv_sec = 0;
  wait.tv_nsec = 200'000'000;
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    const int sig = sigtimedwait(&stop, nullptr, &wait);
    if (sig == SIGINT || sig == SIGTERM) break;
    if (o.duration_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.duration_s) {
      break;
    }
  }
  auto report = [](const char* what, const view::Server* s, const view::LiveView* v) {
    if (s == nullptr) return;
    const auto st = s->stats();
    std::printf(
        "ftwire view: %s: %llu DDS samples, %llu forwarded, %llu clients in all, %llu frames sent, %llu "
        "dropped, %llu bad client messages, %llu upgrades refused, %llu http requests\n",
        what, static_cast<unsigned long long>(v->received()), static_cast<unsigned long long>(v->forwarded()),
        static_cast<unsigned long long>(st.connections), static_cast<unsigned long long>(st.frames_sent),
        static_cast<unsigned long long>(st.frames_dropped), static_cast<unsigned long long>(st.bad_messages),
        static_cast<unsigned long long>(st.rejected_upgrades),
        static_cast<unsigned long long>(st.http_requests));
  };
  report("foxglove", fox.get(), fox_view.get());
  report("web", web.get(), web_view.get());
  std::fflush(stdout);
  fox_view.reset();  // no DDS callback after this, then the servers stop
  web_view.reset();
  return 0;
}

FTWIRE_COMMAND("view", [](CLI::App& app) -> std::function<int()> {
  app.description(
      "Live view of a DDS domain: --foxglove (default) serves the Foxglove WebSocket protocol for Foxglove "
      "Studio; --web serves a 3-D page (wire, truth, markers, obstacles, plan, wrench, chart of a)");
  auto o = std::make_shared<ViewOptions>();
  o->dds.add_to(app);
  app.add_flag("--foxglove", o->foxglove, "serve foxglove.websocket.v1 (port: --port, default 8765)");
  app.add_flag("--web", o->web,
               "serve the 3-D page and its data (port: --port, default 8080; --web-port with --foxglove)");
  app.add_option("--port", o->port, "TCP port (0: any free port, printed)")->check(CLI::Range(0, 65535));
  app.add_option("--web-port", o->web_port, "the page's port when both --foxglove and --web are given")
      ->check(CLI::Range(0, 65535));
  app.add_option("--address", o->address, "listening address (default all interfaces)");
  app.add_option("--web-root", o->web_root, "folder of the page (default bin/../share/ftwire/web)");
  app.add_option("--max-rate", o->max_rate_hz, "most messages per second per sensor channel (0: all)")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--client-buffer-kib", o->client_buffer_kib,
                 "unsent data a client may queue before frames are dropped for it (KiB)")
      ->check(CLI::Range(16.0, 1048576.0));
  app.add_option("--duration", o->duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e7));
  return [o] { return run_view(*o); };
});

}  // namespace
}  // namespace ftwire::cli
