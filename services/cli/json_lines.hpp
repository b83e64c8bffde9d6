#pragma once
/// @file JSON-lines plumbing shared by the `ftwire` commands that answer one JSON object per
/// input line (`model`, `sim equilibrium`): strict field readers that throw
/// std::invalid_argument with a one-line message, and the read–answer loop.
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace ftwire::cli {

/// A finite number, or std::invalid_argument naming `what`.
inline double json_number(const nlohmann::json& j, const std::string& what) {
  if (!j.is_number()) throw std::invalid_argument("\"" + what + "\" must be a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw std::invalid_argument("\"" + what + "\" must be finite");
  return x;
}

/// in[key] as an array of exactly N finite numbers.
template <int N>
Eigen::Matrix<double, N, 1> json_vector(const nlohmann::json& in, const char* key) {
  if (!in.contains(key)) throw std::invalid_argument(std::string("missing \"") + key + "\"");
  const nlohmann::json& j = in.at(key);
  if (!j.is_array() || j.size() != N)
    throw std::invalid_argument(std::string("\"") + key + "\" must be an array of " + std::to_string(N) +
                                " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = json_number(j[static_cast<std::size_t>(i)], key);
  return v;
}

/// in[key] as a 4×4 row-major matrix of finite numbers whose last row is (0, 0, 0, 1).
inline Eigen::Matrix4d json_matrix4(const nlohmann::json& in, const char* key) {
  if (!in.contains(key)) throw std::invalid_argument(std::string("missing \"") + key + "\"");
  const nlohmann::json& j = in.at(key);
  const std::string shape = std::string("\"") + key + "\" must be a 4x4 matrix (array of 4 rows)";
  if (!j.is_array() || j.size() != 4) throw std::invalid_argument(shape);
  Eigen::Matrix4d T;
  for (std::size_t i = 0; i < 4; ++i) {
    if (!j[i].is_array() || j[i].size() != 4) throw std::invalid_argument(shape);
    for (std::size_t k = 0; k < 4; ++k)
      T(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = json_number(j[i][k], key);
  }
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw std::invalid_argument(std::string("\"") + key + "\" last row must be 0 0 0 1");
  return T;
}

/// in[key] as an integer in [lo, hi], or `fallback` when the key is absent.
inline int json_int_in(const nlohmann::json& in, const char* key, int lo, int hi, int fallback) {
  if (!in.contains(key)) return fallback;
  const nlohmann::json& j = in.at(key);
  if (!j.is_number_integer() || j.get<long>() < lo || j.get<long>() > hi)
    throw std::invalid_argument(std::string("\"") + key + "\" must be an integer in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
  return j.get<int>();
}

/// Answers every non-blank line of `in` with handler(object) on one line of `out`, in order.
/// A line that is not a JSON object, or whose handler throws, is answered by {"error": "..."}.
/// Returns 0, or 2 if any line was answered with an error.
inline int run_json_lines(const std::function<nlohmann::json(const nlohmann::json&)>& handler,
                          std::istream& in = std::cin, std::ostream& out = std::cout) {
  std::string line;
  bool any_error = false;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json answer;
    try {
      const nlohmann::json request = nlohmann::json::parse(line);
      if (!request.is_object()) throw std::invalid_argument("each line must be a JSON object");
      answer = handler(request);
    } catch (const nlohmann::json::exception& e) {
      answer = nlohmann::json{{"error", std::string("bad JSON: ") + e.what()}};
      any_error = true;
    } catch (const std::exception& e) {
      answer = nlohmann::json{{"error", e.what()}};
      any_error = true;
    }
    out << answer.dump() << '\n' << std::flush;
  }
  return any_error ? 2 : 0;
}

}  // namespace ftwire::cli
