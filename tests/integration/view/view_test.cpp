/// `ftwire view` in a real process over real DDS, read by clients ftwire did not write. This
/// process publishes known wire shapes, truth, markers, a scene, a plan and wire states; a
/// Foxglove client from npm (@foxglove/ws-protocol) must decode exactly those, every
/// SceneUpdate must satisfy Foxglove's own JSON Schema; misbehaving and stuck clients must not
/// stop the others; and the web page in headless Chromium must draw the wire where it is.
#include <gtest/gtest.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"
#include "ftwire/view/scene_json.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;
using Points = std::vector<std::array<double, 3>>;

const std::string kNpmDir = FTWIRE_VIEW_TEST_NPM_DIR;
const std::string kWebDir = FTWIRE_VIEW_WEB_DIR;

/// Why the npm tools are unusable (empty: usable): the build's stamp says "ok" when fetched.
std::string npm_missing(const std::string& stamp) {
  std::ifstream in(stamp);
  std::string line;
  if (!in || !std::getline(in, line)) return "no npm stamp " + stamp + " (build the target first)";
  return line == "ok" ? "" : line;
}

std::string which(const std::string& name) {
  for (const char* dir : {"/usr/bin", "/usr/local/bin", "/bin"}) {
    const auto p = fs::path(dir) / name;
    if (fs::exists(p)) return p.string();
  }
  return "";
}

/// Known shapes: arcs in the x–z plane at a fixed y (m), `n` points.
Points arc(double y, double amplitude, double periods, int n = 41) {
  Points p;
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / (n - 1);
    p.push_back({0.6 * t, y, amplitude * std::sin(M_PI * periods * t)});
  }
  return p;
}

std::vector<geometry_msgs::msg::Point> to_points(const Points& pts) {
  std::vector<geometry_msgs::msg::Point> out;
  for (const auto& p : pts) {
    geometry_msgs::msg::Point q;
    q.x(p[0]);
    q.y(p[1]);
    q.z(p[2]);
    out.push_back(q);
  }
  return out;
}

json points_json(const Points& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back({p[0], p[1], p[2]});
  return a;
}

/// The `ftwire view` child and its port (parsed from its first lines).
struct ViewProcess {
  std::unique_ptr<ChildProcess> child;
  int port = 0;
  ViewProcess(const std::vector<std::string>& args, const std::string& log_dir) {
    std::vector<std::string> argv{binary("ftwire"), "view"};
    argv.insert(argv.end(), args.begin(), args.end());
    child = std::make_unique<ChildProcess>(argv, std::vector<std::string>{}, log_dir, "view");
    const std::regex re(R"((ws|http)://[^:]+:([0-9]+))");
    for (int i = 0; i < 200 && port == 0 && child->running(); ++i) {
      std::smatch m;
      const std::string out = child->stdout_text();
      if (std::regex_search(out, m, re)) port = std::stoi(m[2]);
      std::this_thread::sleep_for(50ms);
    }
  }
};

/// This process as the publishers of every topic the view shows; publishes from a thread at
/// `rate_hz` until stopped. Shape 1 until `use_shape2` is set.
struct Publishers {
  std::shared_ptr<dds::Participant> participant;
  dds::Publisher<wire_msgs::msg::WireShapePubSubType> shape;
  dds::Publisher<wire_msgs::msg::WireTruthPubSubType> truth;
  dds::Publisher<wire_msgs::msg::MarkerSetPubSubType> markers;
  dds::Publisher<wire_msgs::msg::ScenePubSubType> scene;
  dds::Publisher<wire_msgs::msg::PlanResultPubSubType> plan;
  dds::Publisher<wire_msgs::msg::WireStatePubSubType> state;
  Points estimate1, estimate2, truth1, truth2;
  std::atomic<bool> use_shape2{false};
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> seq{0};
  std::thread thread;

  static std::shared_ptr<dds::Participant> make(int domain) {
    dds::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = "view-test";
    std::string error;
    auto p = dds::Participant::create(pc, &error);
    if (!p) throw std::runtime_error(error);
    return p;
  }
  explicit Publishers(int domain)
      : participant(make(domain)),
        shape(participant, dds::topics::kShape, dds::Role::kSensorStream),
        truth(participant, dds::topics::kTruth, dds::Role::kSensorStream),
        markers(participant, dds::topics::kMarkers, dds::Role::kSensorStream),
        scene(participant, dds::topics::kScene, dds::Role::kLatched),
        plan(participant, dds::topics::kPlanResult, dds::Role::kReliable),
        state(participant, dds::topics::kWireState, dds::Role::kSensorStream),
        estimate1(arc(-0.05, 0.15, 1.0)),
        estimate2(arc(-0.05, 0.12, 2.0)),
        truth1(arc(-0.08, -0.10, 1.0)),
        truth2(arc(-0.08, -0.14, 1.0)) {}
  ~Publishers() { halt(); }

  static wire_msgs::msg::Scene known_scene() {
    wire_msgs::msg::Scene s;
    s.header().stamp(dds::to_msg_time(dds::now_ns()));
    s.revision(3);
    wire_msgs::msg::Obstacle box;
    box.id("box");
    box.kind(wire_msgs::msg::Obstacle_Constants::BOX);
    box.pose().position().x(0.3);
    box.pose().position().y(0.2);
    box.pose().position().z(0.3);
    box.pose().orientation().w(1.0);
    box.size().x(0.1);
    box.size().y(0.2);
    box.size().z(0.05);
    wire_msgs::msg::Obstacle cyl = box;
    cyl.id("post");
    cyl.kind(wire_msgs::msg::Obstacle_Constants::CYLINDER);
    cyl.pose().position().x(0.5);
    cyl.radius(0.02);
    cyl.length(0.3);
    wire_msgs::msg::Obstacle ball = box;
    ball.id("ball");
    ball.kind(wire_msgs::msg::Obstacle_Constants::SPHERE);
    ball.pose().position().x(0.1);
    ball.radius(0.03);
    s.obstacles({box, cyl, ball});
    return s;
  }
  static wire_msgs::msg::PlanResult known_plan(const Points& goal) {
    wire_msgs::msg::PlanResult r;
    r.header().stamp(dds::to_msg_time(dds::now_ns()));
    r.success(true);
    for (int i = 0; i < 4; ++i) {
      wire_msgs::msg::Waypoint w;
      w.b().position().x(0.6 - 0.02 * i);
      w.b().position().y(0.1);
      w.b().position().z(-0.01 * i);
      w.b().orientation().w(1.0);
      if (i == 3) w.shape(to_points(goal));
      r.waypoints().push_back(w);
    }
    return r;
  }
  /// a for sequence number k: known function of k (N·m, N).
  static std::array<double, 6> a_of(std::uint64_t k) {
    const double s = 1e-3 * static_cast<double>(k % 1000);
    return {0.05 + s, -0.1, 0.2, -2.0, 0.5 - s, 8.0};
  }

  void start(double rate_hz) {
    if (!scene.wait_for_readers(1, 10s)) throw std::runtime_error("the view's scene reader did not match");
    scene.publish(known_scene());
    thread = std::thread([this, rate_hz] {
      const auto period = std::chrono::duration<double>(1.0 / rate_hz);
      int n = 0;
      while (!stop.load()) {
        const auto stamp = dds::to_msg_time(dds::now_ns());
        const bool two = use_shape2.load();
        wire_msgs::msg::WireShape ws;
        ws.header().stamp(stamp);
        ws.points(to_points(two ? estimate2 : estimate1));
        shape.publish(ws);
        wire_msgs::msg::WireTruth wt;
        wt.header().stamp(stamp);
        wt.points(to_points(two ? truth2 : truth1));
        truth.publish(wt);
        wire_msgs::msg::MarkerSet ms;
        ms.header().stamp(stamp);
        Points mk;
        for (std::size_t i = 5; i < truth1.size(); i += 10) mk.push_back({truth1[i][0], 0.0, truth1[i][2]});
        ms.markers(to_points(mk));
        markers.publish(ms);
        wire_msgs::msg::WireState st;
        st.header().stamp(stamp);
        const auto k = seq.fetch_add(1) + 1;
        st.seq(k);
        st.a(a_of(k));
        st.source("view-test");
        state.publish(st);
        if (n++ % 50 == 0) plan.publish(known_plan(estimate2));
        std::this_thread::sleep_for(period);
      }
    });
  }
  void halt() {
    stop.store(true);
    if (thread.joinable()) thread.join();
  }
};

Points line_points(const json& update, const std::string& id) {
  Points out;
  for (const auto& e : update.at("entities")) {
    if (e.at("id") != id) continue;
    for (const auto& p : e.at("lines").at(0).at("points")) out.push_back({p["x"], p["y"], p["z"]});
  }
  return out;
}

void expect_same(const Points& got, const Points& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(got[i][j], want[i][j], 1e-12) << what << " point " << i;
  }
}

class View : public ::testing::Test {
 protected:
  void SetUp() override {
    if (auto why = npm_missing(kNpmDir + "/npm.stamp"); !why.empty())
      GTEST_SKIP() << "npm test tools: " << why;
    node_ = which("node");
    if (node_.empty()) GTEST_SKIP() << "node not found (deploy/install-deps.sh installs nodejs)";
    log_ = temp_dir("view");
  }
  /// Runs a node script of this folder to completion; its stdout as JSON.
  json run_node(const std::string& script, const std::vector<std::string>& args,
                std::chrono::seconds timeout) {
    std::vector<std::string> argv{node_,
                                  std::string(FTWIRE_SOURCE_DIR) + "/tests/integration/view/" + script};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess node(argv, {"NODE_PATH=" + kNpmDir + "/node_modules"}, log_, script);
    const auto rc = node.wait(timeout);
    EXPECT_TRUE(rc.has_value()) << script << " did not finish; stderr: " << node.stderr_text();
    const std::string out = node.stdout_text();
    const auto j = json::parse(out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << script << " printed no JSON: " << out
                                   << "\nstderr: " << node.stderr_text();
    return j.is_discarded() ? json::object() : j;
  }
  std::string node_, log_;
};

TEST_F(View, FoxgloveClientDecodesWhatDdsCarried) {
  const int domain = domain::kViewFoxglove;
  ViewProcess view({"--foxglove", "--port", "0", "--domain", std::to_string(domain), "--max-rate", "100"},
                   log_);
  ASSERT_GT(view.port, 0) << "no port printed; stderr: " << view.child->stderr_text();
  Publishers pub(domain);
  pub.start(50.0);
  const json r =
      run_node("foxglove_client.js", {"ws://127.0.0.1:" + std::to_string(view.port), "3", "30"}, 40s);
  pub.halt();
  ASSERT_TRUE(r.contains("topics")) << r.dump();

  // Advertised: seven JSON channels, schemas that parse, SceneUpdates named as Foxglove knows them.
  std::map<std::string, std::string> schema_of;
  for (const auto& c : r["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_TRUE(c["schemaIsJson"].get<bool>()) << c["topic"];
    schema_of[c["topic"]] = c["schemaName"];
  }
  for (const char* t :
       {"/wire/shape", "/wire/truth", "/wire/markers", "/wire/obstacles", "/wire/plan", "/wire/wrench"}) {
    EXPECT_EQ(schema_of[t], "foxglove.SceneUpdate") << t;
  }
  EXPECT_EQ(schema_of["/wire/ft"], "wire_msgs/WireState");
  const auto& topics = r["topics"];
  for (const auto& [topic, t] : topics.items()) {
    EXPECT_GE(t["count"].get<int>(), topic == "/wire/obstacles" ? 1 : 3)
        << topic << " (latched topics are resent on subscribe; " << t.dump() << ")";
    EXPECT_TRUE(t["invalid"].empty()) << topic << " breaks Foxglove's schema: " << t["invalid"].dump();
  }
  if (::testing::Test::HasFailure()) return;

  // Content: exactly what went over DDS.
  expect_same(line_points(topics["/wire/shape"]["last"], "estimate"), pub.estimate1, "estimate");
  expect_same(line_points(topics["/wire/truth"]["last"], "truth"), pub.truth1, "truth");
  expect_same(line_points(topics["/wire/plan"]["last"], "goal"), pub.estimate2, "goal shape");
  const Points path = line_points(topics["/wire/plan"]["last"], "path");
  ASSERT_EQ(path.size(), 4U);
  EXPECT_NEAR(path[3][0], 0.54, 1e-12);
  EXPECT_NEAR(path[3][2], -0.03, 1e-12);
  const auto& spheres = topics["/wire/markers"]["last"]["entities"][0]["spheres"];
  ASSERT_EQ(spheres.size(), 4U);
  EXPECT_NEAR(spheres[1]["pose"]["position"]["x"].get<double>(), pub.truth1[15][0], 1e-12);
  EXPECT_NEAR(spheres[1]["pose"]["position"]["z"].get<double>(), pub.truth1[15][2], 1e-12);

  const auto& obstacles = topics["/wire/obstacles"]["last"];
  EXPECT_EQ(obstacles["deletions"][0]["type"], 1);  // replaces the previous scene
  std::map<std::string, json> by_id;
  for (const auto& e : obstacles["entities"]) by_id[e["id"]] = e;
  ASSERT_EQ(by_id.size(), 3U);
  const auto& cube = by_id["obstacle/box"]["cubes"][0];
  EXPECT_DOUBLE_EQ(cube["size"]["x"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(cube["size"]["y"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(cube["pose"]["position"]["z"].get<double>(), 0.3);
  const auto& cyl = by_id["obstacle/post"]["cylinders"][0];
  EXPECT_DOUBLE_EQ(cyl["size"]["x"].get<double>(), 0.04);  // diameter from the 0.02 m radius
  EXPECT_DOUBLE_EQ(cyl["size"]["z"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(by_id["obstacle/ball"]["spheres"][0]["size"]["z"].get<double>(), 0.06);

  // Wire state: a is the known function of the sequence number that came with it.
  const auto& ws = topics["/wire/ft"]["last"];
  const auto k = ws["seq"].get<std::uint64_t>();
  ASSERT_GE(k, 1U);
  const auto a = Publishers::a_of(k);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(ws["a"][i].get<double>(), a[static_cast<std::size_t>(i)]) << i;
  EXPECT_DOUBLE_EQ(ws["force"]["z"].get<double>(), a[5]);
  EXPECT_EQ(ws["source"], "view-test");
  // Wrench arrows: the force arrow points along f, 0.02 m per newton in all.
  const auto& arrows = topics["/wire/wrench"]["last"]["entities"][0]["arrows"];
  ASSERT_EQ(arrows.size(), 2U);
  const auto& q = arrows[0]["pose"]["orientation"];
  const double qx = q["x"], qy = q["y"], qz = q["z"], qw = q["w"];
  // The image of the x axis under q: first column of its rotation matrix.
  const std::array<double, 3> ex{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qw * qz),
                                 2 * (qx * qz - qw * qy)};
  // f = (-2, 0.5 - s, 8) N with 0 ≤ s < 1 (a_of), so |f| lies in [8.24, 8.28] N.
  EXPECT_NEAR(ex[0], -2.0 / 8.26, 0.01);
  EXPECT_NEAR(ex[2], 8.0 / 8.26, 0.01);
  const double len = arrows[0]["shaft_length"].get<double>() + arrows[0]["head_length"].get<double>();
  EXPECT_GT(len, 0.02 * 8.24);
  EXPECT_LT(len, 0.02 * 8.28);

  const int rc = view.child->terminate();
  EXPECT_EQ(rc, 0) << view.child->stderr_text();
}

TEST_F(View, BadAndStuckClientsDoNotStopTheOthers) {
  const int domain = domain::kViewClients;
  ViewProcess view({"--foxglove", "--port", "0", "--domain", std::to_string(domain), "--max-rate", "100",
                    "--client-buffer-kib", "64"},
                   log_);
  ASSERT_GT(view.port, 0) << "no port printed; stderr: " << view.child->stderr_text();
  Publishers pub(domain);
  // Big shapes (500 points, ~40 kB of JSON each) fill a stuck client's socket in well under a second.
  pub.estimate1 = arc(-0.05, 0.15, 1.0, 500);
  pub.start(100.0);
  const json r = run_node("bad_clients.js", {"ws://127.0.0.1:" + std::to_string(view.port), "4"}, 60s);
  pub.halt();
  EXPECT_EQ(r["noSubprotocol"]["status"], 400) << r.dump();
  const auto& bad = r["badMessages"];
  EXPECT_EQ(bad["statuses"].size(), bad["sent"].get<std::size_t>())
      << "one status per bad message: " << bad.dump();
  for (const auto& s : bad["statuses"]) EXPECT_GE(s["level"].get<int>(), 1) << s.dump();
  EXPECT_EQ(bad["closeCode"], 1009) << "oversized message: close 'message too big'";
  // While one client is stuck, a good one still gets the shapes at the view's rate (100 Hz;
  // the publisher's 100 Hz through sleep gives somewhat less).
  EXPECT_GT(r["goodClient"]["rate"].get<double>(), 40.0) << r.dump();
  EXPECT_TRUE(view.child->running()) << view.child->stderr_text();
  const int rc = view.child->terminate();
  EXPECT_EQ(rc, 0) << view.child->stderr_text();
  std::smatch m;
  const std::string out = view.child->stdout_text();
  ASSERT_TRUE(
      std::regex_search(out, m, std::regex(R"(([0-9]+) frames sent, ([0-9]+) dropped, ([0-9]+) bad)")))
      << out;
  EXPECT_GT(std::stoull(m[2]), 0U) << "the stuck client had frames dropped for it: " << out;
  EXPECT_GE(std::stoull(m[3]), bad["sent"].get<std::uint64_t>()) << out;
}

TEST_F(View, PageDrawsTheWireWhereItIs) {
  const std::string chromium = which("chromium");
  if (chromium.empty()) GTEST_SKIP() << "chromium not found (deploy/install-deps.sh e2e group installs it)";
  if (auto why = npm_missing(kWebDir + "/vendor/npm.stamp"); !why.empty())
    GTEST_SKIP() << "three.js: " << why;
  const int domain = domain::kViewPage;
  ViewProcess view({"--web", "--port", "0", "--domain", std::to_string(domain), "--max-rate", "100"}, log_);
  ASSERT_GT(view.port, 0) << "no port printed; stderr: " << view.child->stderr_text();
  Publishers pub(domain);
  const std::string out_dir = std::string(FTWIRE_VIEW_TEST_OUT_DIR);
  fs::create_directories(out_dir);
  fs::remove(out_dir + "/phase1.done");
  const view::SceneStyle style;
  const double ppm = 1000;
  auto rgb = [](const view::Rgba& c) { return json{c.r * 255, c.g * 255, c.b * 255}; };
  const json shapes{
      {"camera", {{"cx", 0.3}, {"cy", 0.0}, {"cz", 0.0}, {"ppm", ppm}, {"width", 800}, {"height", 500}}},
      {"estimate1", points_json(pub.estimate1)},
      {"estimate2", points_json(pub.estimate2)},
      {"truth1", points_json(pub.truth1)},
      {"truth2", points_json(pub.truth2)},
      {"colors", {{"estimate", rgb(view::colors::kEstimate)}, {"truth", rgb(view::colors::kTruth)}}},
      {"radius_px", style.wire_thickness_m / 2 * ppm}};
  const std::string shapes_file = log_ + "/shapes.json";
  std::ofstream(shapes_file) << shapes.dump();
  pub.start(100.0);
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done.load()) {
      if (fs::exists(out_dir + "/phase1.done")) pub.use_shape2.store(true);
      std::this_thread::sleep_for(20ms);
    }
  });
  const json r =
      run_node("page_test.js",
               {chromium, "http://127.0.0.1:" + std::to_string(view.port) + "/", shapes_file, out_dir}, 120s);
  done.store(true);
  watcher.join();
  pub.halt();
  ASSERT_FALSE(r.contains("error")) << r.dump();
  EXPECT_TRUE(r["consoleErrors"].empty()) << r["consoleErrors"].dump();
  for (const char* phase : {"phase1", "phase2"}) {
    for (const char* wire : {"estimate", "truth"}) {
      const auto& c = r[phase][wire];
      EXPECT_GT(c["pixels"].get<int>(), 1500) << phase << " " << wire << ": " << c.dump();
      EXPECT_GT(c["insideFraction"].get<double>(), 0.98) << phase << " " << wire << ": " << c.dump();
      EXPECT_GT(c["coverage"].get<double>(), 0.95) << phase << " " << wire << ": " << c.dump();
    }
  }
  // The comparison tells shapes apart: the estimate of each phase does not fit the other shape.
  EXPECT_LT(r["phase1"]["estimateAgainstShape2"]["insideFraction"].get<double>(), 0.6) << r["phase1"].dump();
  EXPECT_LT(r["phase2"]["estimateAgainstShape1"]["insideFraction"].get<double>(), 0.6) << r["phase2"].dump();
  // The page draws new data (the data come at 100 Hz) above the issue's target of 30 frames/s, in
  // software rendering (SwiftShader) on a loaded 2-core machine: 32–53 frames/s with the fixed
  // camera, 19–41 as a user sees it (a trivial three.js scene: ~59, the 60 Hz of the animation
  // frames). Gates against regressions, with room for a loaded machine: 24 frames/s (80 % of the
  // target; the shader recompilation fixed here gave 4.8) and the user's view about half its
  // lowest figure.
  EXPECT_GE(r["fps"]["newData"].get<double>(), 24.0) << r["fps"].dump();
  EXPECT_GE(r["fpsUser"]["newData"].get<double>(), 10.0) << r["fpsUser"].dump();
  std::printf("page frame rate: %.1f frames/s with new data, %.1f animation frames/s, %.1f messages/s\n",
              r["fps"]["newData"].get<double>(), r["fps"]["animation"].get<double>(),
              r["fps"]["messages"].get<double>());
  std::printf(
      "page frame rate as a user sees it (perspective, chart, 1100x700): %.1f frames/s with new data, "
      "%.1f animation frames/s\n",
      r["fpsUser"]["newData"].get<double>(), r["fpsUser"]["animation"].get<double>());
  EXPECT_TRUE(fs::exists(out_dir + "/view.png"));
  const int rc = view.child->terminate();
  EXPECT_EQ(rc, 0) << view.child->stderr_text();
}

}  // namespace
}  // namespace ftwire::test
