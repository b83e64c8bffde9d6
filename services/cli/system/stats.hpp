#pragma once
/// @file Summary statistics of an experiment condition (finite values only).
#include <nlohmann/json.hpp>
#include <vector>

namespace ftwire::cli::system {

struct Summary {
  int n = 0;          ///< finite values
  double mean = 0.0;  ///< NaN when n = 0
  double std = 0.0;   ///< sample standard deviation (n − 1); 0 when n < 2
  double max = 0.0;   ///< NaN when n = 0
};

Summary summarize(const std::vector<double>& values);
nlohmann::json to_json(const Summary& s);
/// x as a JSON number, or null when not finite (JSON has no NaN).
nlohmann::json finite_or_null(double x);

}  // namespace ftwire::cli::system
