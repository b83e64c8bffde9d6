/// ftwire-probe: the smallest service built on the service base, used to test the base in a
/// real process (flags, config errors, health, signals, exit codes).
#include "ftwire/service/service.hpp"

namespace {
class Probe : public ftwire::service::Service {
 public:
  std::string name() const override { return "ftwire-probe"; }
  std::string describe() const override { return "test probe: consumes nothing, produces health"; }
  void configure(const ftwire::config::Config& c) override {
    c.allow_only({"rate_hz", "label"});
    rate_hz_ = c.number("rate_hz", 10.0, 0.1, 1000.0);
    label_ = c.get<std::string>("label", "probe");
  }
  void start(ftwire::service::Context&) override {}
  bool tick(ftwire::service::Context& ctx) override {
    ctx.health->count_in(static_cast<std::uint64_t>(rate_hz_ / 10.0));
    return true;
  }

 private:
  double rate_hz_ = 10.0;
  std::string label_;
};
}  // namespace

int main(int argc, char** argv) {
  Probe probe;
  return ftwire::service::run_service(probe, argc, argv);
}
