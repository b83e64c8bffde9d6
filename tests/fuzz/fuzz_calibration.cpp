// Fuzz harness: calibration files (sensing::load_calibration; ftwire-sensing `calibration:`,
// `ftwire estimate --calibration`).
//
// Input: the bytes of a calibration JSON file. Invariants (calibration.hpp's contract): a refusal
// is nullptr with a one-line error naming the file; an accepted calibration maps finite wrenches
// to finite wrenches, and save_calibration → load_calibration gives the same map back.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "ftwire/sensing/calibration.hpp"
#include "fuzz_check.hpp"
#include "fuzz_temp_file.hpp"

namespace se = ftwire::sensing;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ftwire::fuzz::write_temp_file("calibration", ".json", data, size);
  std::string error;
  std::unique_ptr<se::Calibration> cal;
  try {
    cal = se::load_calibration(path, error);
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("load_calibration threw: ") + e.what());
  }
  if (!cal) {
    FTWIRE_FUZZ_CHECK(ftwire::fuzz::one_line(error), "error is not one line: " + error);
    FTWIRE_FUZZ_CHECK(error.find(path) != std::string::npos, "error does not name the file: " + error);
    return 0;
  }
  const se::Vec6 probes[] = {se::Vec6::Zero(), (se::Vec6() << 0.01, -0.02, 0.03, 0.5, -0.4, 0.3).finished(),
                             (se::Vec6() << -0.3, 0.2, -0.1, -5.0, 4.0, 6.0).finished()};
  for (const auto& w : probes)
    FTWIRE_FUZZ_CHECK(cal->apply(w).allFinite(),
                      "finite wrench mapped to a non-finite one (" + cal->type() + ")");
  const std::string again = path + ".again.json";
  std::optional<std::string> saved;
  if (const auto* lin = dynamic_cast<const se::LinearCalibration*>(cal.get()))
    saved = se::save_calibration(*lin, again);
  else if (const auto* quad = dynamic_cast<const se::QuadraticCalibration*>(cal.get()))
    saved = se::save_calibration(*quad, again);
  else
    return 0;  // a registered loader of another type: its own tests round-trip it
  FTWIRE_FUZZ_CHECK(!saved, "save_calibration failed: " + saved.value_or(""));
  std::string error2;
  const auto back = se::load_calibration(again, error2);
  FTWIRE_FUZZ_CHECK(back != nullptr, "saved calibration does not load again: " + error2);
  for (const auto& w : probes) {
    const se::Vec6 x = cal->apply(w), y = back->apply(w);
    FTWIRE_FUZZ_CHECK((x - y).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + x.cwiseAbs().maxCoeff()),
                      "round trip changed the map (" + cal->type() + ")");
  }
  return 0;
}
