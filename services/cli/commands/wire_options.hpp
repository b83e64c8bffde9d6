#pragma once
/// @file Option parsing shared by the commands that evaluate or fit the shape on a recording
/// (`ftwire estimate`, `ftwire calibrate-shape`): numbers, comma lists and the wire model from
/// --wire PRESET or --c c1,c2,c3 --length L. Every problem is a BadInput (one line, exit 2).
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftwire/rod/wire_params.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::cli::wire_options {

/// Bad input: one line, exit code 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A finite number, all of `s`.
inline double parse_number(const std::string& s, const char* option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    throw BadInput(std::string(option) + ": not a number ('" + s + "')");
  return v;
}

/// Exactly n comma-separated finite numbers (`what` names them in the message).
inline std::vector<double> parse_list(const std::string& s, const char* option, std::size_t n,
                                      const char* what = "numbers") {
  std::stringstream ss(s);
  std::string cell;
  std::vector<double> v;
  while (std::getline(ss, cell, ',')) v.push_back(parse_number(cell, option));
  if (v.size() != n || s.empty() || s.back() == ',')
    throw BadInput(std::string(option) + ": expected " + std::to_string(n) + " comma-separated " + what);
  return v;
}

/// An integer in [lo, hi].
inline int parse_int(const std::string& s, const char* option, int lo, int hi) {
  const double v = parse_number(s, option);
  if (std::floor(v) != v || v < lo || v > hi)
    throw BadInput(std::string(option) + ": must be an integer in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "] (got '" + s + "')");
  return static_cast<int>(v);
}

/// The wire model: a simulator preset (c, L, radius), overridden by --c (N·m²) and --length (m)
/// where given; both of those without a preset. `rho_a` (kg/m): the preset's line density, left
/// alone without a preset. `preset_option` names the preset's option in the message.
inline rod::WireParams wire_params(const std::string& preset, const std::string& c_text,
                                   const std::string& length_text, std::optional<double>* rho_a = nullptr,
                                   const char* preset_option = "--wire") {
  rod::WireParams p;
  if (!preset.empty()) {
    try {
      const sim::Wire w = sim::preset(preset);
      p.c = w.c;
      p.L = w.L;
      p.radius = w.radius;
      if (rho_a != nullptr) *rho_a = w.rho_a;
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
  } else if (c_text.empty() || length_text.empty()) {
    throw BadInput(std::string("the wire model is needed: ") + preset_option +
                   " PRESET or --c c1,c2,c3 and --length L");
  }
  if (!c_text.empty()) {
    const auto c = parse_list(c_text, "--c", 3, "stiffnesses c1,c2,c3 (N·m²)");
    p.c = geometry::Vec3(c[0], c[1], c[2]);
  }
  if (!length_text.empty()) p.L = parse_number(length_text, "--length");
  if (auto e = p.validate()) throw BadInput("wire model: " + *e);
  return p;
}

}  // namespace ftwire::cli::wire_options
