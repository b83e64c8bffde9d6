// `ftwire model forward|shoot|fit` and `ftwire sim equilibrium` through the built executable: one
// answer per line in order, the answers consistent with each other (tip = last point, J against
// finite differences of the tip, shoot and fit round trips, gravity-free sim = rod model), bad
// lines answered by an error object while the others are still answered, exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/test/child_process.hpp"

namespace {

using nlohmann::json;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct Answer {
  int exit_code = -1;
  std::vector<json> lines;
};

/// Runs `ftwire <args>` with `input` on stdin; parses every stdout line as JSON.
Answer run_cli(const std::string& args, const std::vector<std::string>& input) {
  const std::filesystem::path dir = ftwire::test::temp_dir("cli-json");
  const auto in_path = dir / "in.jsonl";
  const auto out_path = dir / "out.jsonl";
  {
    std::ofstream f(in_path);
    for (const auto& l : input) f << l << '\n';
  }
  const std::string cmd = ftwire::test::binary("ftwire") + " " + args + " < " + in_path.string() + " > " +
                          out_path.string() + " 2>/dev/null";
  const int status = std::system(cmd.c_str());  // NOLINT(cert-env33-c): test runs a built binary
  Answer a;
  a.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(out_path);
  std::string line;
  while (std::getline(f, line)) a.lines.push_back(json::parse(line));
  std::filesystem::remove_all(dir);
  return a;
}

const json kWire = {{"c", {0.042, 0.055, 0.055}}, {"L", 0.82}};

json with(json base, const json& extra) {
  for (const auto& [k, v] : extra.items()) base[k] = v;
  return base;
}

std::string vec_json(const Vec6& a) { return json(std::vector<double>(a.data(), a.data() + 6)).dump(); }

Eigen::Matrix4d matrix(const json& j) {
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) T(i, k) = j.at(i).at(k).get<double>();
  return T;
}

Vec6 vec6(const json& j) {
  Vec6 v;
  for (int i = 0; i < 6; ++i) v(i) = j.at(i).get<double>();
  return v;
}

Vec6 moderate() {
  Vec6 a;
  a << 0.03, 0.1, 0.05, -0.6, 0.4, -0.2;
  return a;
}

TEST(CliModel, ForwardAnswersAreConsistentAndJacobianMatchesFiniteDifferences) {
  const Vec6 a = moderate();
  const double h = 1e-6;
  std::vector<std::string> lines;
  lines.push_back(with(kWire, {{"a", json::parse(vec_json(a))}, {"points", 21}}).dump());
  for (int i = 0; i < 6; ++i) {
    for (double s : {h, -h}) {
      Vec6 d = a;
      d(i) += s;
      lines.push_back(with(kWire, {{"a", json::parse(vec_json(d))}, {"points", 2}}).dump());
    }
  }
  const Answer r = run_cli("model forward", lines);
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), lines.size());
  const json& f = r.lines[0];
  ASSERT_EQ(f.at("points").size(), 21U);
  EXPECT_TRUE(f.at("stable").get<bool>());
  EXPECT_FALSE(f.at("singular").get<bool>());
  const Eigen::Matrix4d tip = matrix(f.at("tip"));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.at("points")[0][k].get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(f.at("points")[20][k].get<double>(), tip(k, 3), 1e-9);
  }
  // Points are spaced along the arc: chord ≤ arc length L/20 between neighbours.
  for (std::size_t k = 1; k < 21; ++k) {
    Eigen::Vector3d d;
    for (int j = 0; j < 3; ++j)
      d(j) = f.at("points")[k][j].get<double>() - f.at("points")[k - 1][j].get<double>();
    EXPECT_LE(d.norm(), 0.82 / 20 + 1e-9);
    EXPECT_GE(d.norm(), 0.9 * 0.82 / 20);
  }
  ftwire::geometry::Pose b = ftwire::geometry::Pose::Identity();
  b.matrix() = tip;
  for (int i = 0; i < 6; ++i) {
    ftwire::geometry::Pose bp = ftwire::geometry::Pose::Identity();
    ftwire::geometry::Pose bm = ftwire::geometry::Pose::Identity();
    bp.matrix() = matrix(r.lines[1 + 2 * i].at("tip"));
    bm.matrix() = matrix(r.lines[2 + 2 * i].at("tip"));
    const Vec6 fd =
        (ftwire::geometry::log_se3(b.inverse() * bp) - ftwire::geometry::log_se3(b.inverse() * bm)) / (2 * h);
    for (int k = 0; k < 6; ++k)
      EXPECT_NEAR(f.at("jacobian")[k][i].get<double>(), fd(k), 1e-4 * (1.0 + std::abs(fd(k))))
          << "row " << k << " column " << i;
  }
}

TEST(CliModel, ShootAndFitRoundTrips) {
  const Vec6 a = moderate();
  const Answer fwd =
      run_cli("model forward", {with(kWire, {{"a", json::parse(vec_json(a))}, {"points", 11}}).dump()});
  ASSERT_EQ(fwd.exit_code, 0);
  ASSERT_EQ(fwd.lines.size(), 1U);
  const json tip = fwd.lines[0].at("tip");
  const json markers = fwd.lines[0].at("points");

  const Vec6 seed = 1.05 * a;
  const Answer sh =
      run_cli("model shoot", {with(kWire, {{"b", tip}, {"seed", json::parse(vec_json(seed))}}).dump()});
  ASSERT_EQ(sh.exit_code, 0);
  ASSERT_EQ(sh.lines.size(), 1U);
  EXPECT_TRUE(sh.lines[0].at("converged").get<bool>());
  EXPECT_LT(sh.lines[0].at("residual").get<double>(), 1e-9);
  EXPECT_LT((vec6(sh.lines[0].at("a")) - a).norm(), 1e-6 * a.norm());

  for (bool ordered : {true, false}) {
    const Answer fit =
        run_cli("model fit", {with(kWire, {{"markers", markers}, {"ordered", ordered}}).dump()});
    ASSERT_EQ(fit.exit_code, 0);
    ASSERT_EQ(fit.lines.size(), 1U);
    EXPECT_LT(fit.lines[0].at("rms").get<double>(), 1e-5) << "ordered " << ordered;
    EXPECT_LT((vec6(fit.lines[0].at("a")) - a).norm(), 1e-3 * a.norm()) << "ordered " << ordered;
  }
}

TEST(CliModel, BadLinesGetErrorsAndTheOthersAreStillAnswered) {
  const std::string good = with(kWire, {{"a", json::parse(vec_json(moderate()))}, {"points", 3}}).dump();
  const std::vector<std::string> lines = {
      good,
      "{\"c\": [0.042, 0.055, 0.055], \"L\": 0.82, \"a\": [NaN, 0, 0, 0, 0, 0]}",  // NaN is not JSON
      with(kWire, {{"a", {1, 2, 3}}}).dump(),                                      // wrong length
      with(kWire, {{"c", {0.042, 0.0, 0.055}}, {"a", json::parse(vec_json(moderate()))}}).dump(),  // c ≤ 0
      with(kWire, {{"L", -1.0}, {"a", json::parse(vec_json(moderate()))}}).dump(),                 // L ≤ 0
      with(kWire, {{"a", {0.1, 0, 0, -0.5, 0, 0}}}).dump(),  // singular set
      "[1, 2, 3]",                                           // not an object
      "{\"c\": [0.042",                                      // unparsable
      good,
  };
  const Answer r = run_cli("model forward", lines);
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.lines.size(), lines.size());
  EXPECT_FALSE(r.lines.front().contains("error"));
  EXPECT_FALSE(r.lines.back().contains("error"));
  EXPECT_EQ(r.lines.front(), r.lines.back());
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    ASSERT_TRUE(r.lines[i].contains("error")) << "line " << i;
    const std::string msg = r.lines[i].at("error").get<std::string>();
    EXPECT_FALSE(msg.empty());
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one-line error expected: " << msg;
  }
  EXPECT_NE(r.lines[5].at("error").get<std::string>().find("singular"), std::string::npos);
}

TEST(CliModel, IntegratorsAgreeAndAnUnknownOneIsRefused) {
  const json base = with(kWire, {{"a", json::parse(vec_json(moderate()))}, {"points", 11}});
  const Answer r = run_cli("model forward", {base.dump(), with(base, {{"integrator", "lie_rk4"}}).dump(),
                                             with(base, {{"integrator", "cvode"}}).dump(),
                                             with(base, {{"integrator", "euler"}}).dump()});
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.lines.size(), 4U);
  for (std::size_t i = 1; i < 3; ++i) {
    ASSERT_FALSE(r.lines[i].contains("error")) << r.lines[i].dump();
    for (std::size_t k = 0; k < 11; ++k)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(r.lines[i].at("points")[k][j].get<double>(), r.lines[0].at("points")[k][j].get<double>(),
                    1e-6 * 0.82);
  }
  ASSERT_TRUE(r.lines[3].contains("error"));
  EXPECT_NE(r.lines[3].at("error").get<std::string>().find("integrator"), std::string::npos);
}

TEST(CliSim, GravityFreeEquilibriumIsTheRodModel) {
  const Vec6 a = moderate();
  const Answer fwd =
      run_cli("model forward", {with(kWire, {{"a", json::parse(vec_json(a))}, {"points", 11}}).dump()});
  ASSERT_EQ(fwd.exit_code, 0);
  const json line = {{"c", {0.042, 0.055, 0.055}},
                     {"L", 0.82},
                     {"rho_a", 0.05},
                     {"gravity", {0, 0, 0}},
                     {"b", fwd.lines[0].at("tip")},
                     {"seed", json::parse(vec_json(1.03 * a))},
                     {"points", 11}};
  const Answer r = run_cli("sim equilibrium", {line.dump(), "{\"preset\": \"no-such-wire\", \"b\": 1}"});
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.lines.size(), 2U);
  ASSERT_FALSE(r.lines[0].contains("error")) << r.lines[0].dump();
  EXPECT_LT((vec6(r.lines[0].at("a")) - a).norm(), 1e-5 * a.norm());
  for (std::size_t k = 0; k < 11; ++k)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(r.lines[0].at("points")[k][j].get<double>(), fwd.lines[0].at("points")[k][j].get<double>(),
                  1e-6);
  EXPECT_TRUE(r.lines[1].contains("error"));
}

}  // namespace
