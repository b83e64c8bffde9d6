// Fuzz harness: the identification samples CSV (`ftwire identify --from`, identification/csv.hpp).
//
// Input: the text of a CSV file. Invariants (csv.hpp's contract): a refusal is ok = false with a
// one-line error "<source>:<line>: <reason>" and no samples; an acceptance holds ≥ 1 sample, all
// finite, times non-decreasing, unit quaternions; and write_samples_csv → read_samples_csv gives
// the same samples back (round-trip precision).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>

#include "ftwire/identification/csv.hpp"
#include "fuzz_check.hpp"
#include "fuzz_temp_file.hpp"

namespace id = ftwire::identification;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  id::CsvReadResult r;
  try {
    r = id::read_samples_csv(in, "fuzz.csv");
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("read_samples_csv threw: ") + e.what());
  }
  if (!r.ok) {
    FTWIRE_FUZZ_CHECK(ftwire::fuzz::one_line(r.error), "error is not one line: " + r.error);
    FTWIRE_FUZZ_CHECK(r.error.rfind("fuzz.csv", 0) == 0, "error does not name the source: " + r.error);
    return 0;
  }
  FTWIRE_FUZZ_CHECK(!r.samples.empty(), "accepted with no samples");
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const auto& s = r.samples[i];
    FTWIRE_FUZZ_CHECK(std::isfinite(s.t) && s.a.allFinite() && s.b.matrix().allFinite(),
                      "non-finite value in sample " + std::to_string(i));
    FTWIRE_FUZZ_CHECK(std::abs(s.b.linear().determinant() - 1.0) < 1e-6,
                      "rotation not proper in sample " + std::to_string(i));
    FTWIRE_FUZZ_CHECK(i == 0 || s.t >= r.samples[i - 1].t, "time goes backwards at " + std::to_string(i));
  }
  std::stringstream again;
  id::write_samples_csv(again, r.samples);
  const auto back = id::read_samples_csv(again, "again.csv");
  FTWIRE_FUZZ_CHECK(back.ok, "written samples do not read back: " + back.error);
  FTWIRE_FUZZ_CHECK(back.samples.size() == r.samples.size(), "round trip changed the sample count");
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    FTWIRE_FUZZ_CHECK(back.samples[i].t == r.samples[i].t && back.samples[i].a == r.samples[i].a,
                      "round trip changed sample " + std::to_string(i));
    FTWIRE_FUZZ_CHECK((back.samples[i].b.matrix() - r.samples[i].b.matrix()).cwiseAbs().maxCoeff() < 1e-12,
                      "round trip changed the pose of sample " + std::to_string(i));
  }
  return 0;
}
