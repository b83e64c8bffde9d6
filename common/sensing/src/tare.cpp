#include "ftwire/sensing/tare.hpp"

#include <stdexcept>

#include "ftwire/sensing/flags.hpp"

namespace ftwire::sensing {

std::optional<std::string> TareConfig::validate() const {
  if (samples < 1) return "tare.samples must be >= 1 (got " + std::to_string(samples) + ")";
  if (!bias.allFinite()) return "tare.bias must be finite";
  return std::nullopt;
}

Tare::Tare(const TareConfig& config) : n_(config.samples), bias_(config.bias) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
}

void Tare::request() {
  sum_.setZero();
  collected_ = 0;
}

Vec6 Tare::apply(const Vec6& w, std::uint32_t& flags) {
  if (collected_ >= 0) {
    if (is_valid(flags) && w.allFinite()) {
      sum_ += w;
      ++collected_;
    }
    if (collected_ >= n_) {
      bias_ = sum_ / static_cast<double>(n_);
      collected_ = -1;
    } else {
      flags |= kFlagTaring;
    }
  }
  return w - bias_;
}

}  // namespace ftwire::sensing
