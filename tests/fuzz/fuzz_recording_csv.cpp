// Fuzz harness: the recording CSV of shared/data (`ftwire estimate`, `calibrate`, `calibrate-shape`;
// sensing::read_calibration_csv).
//
// Input: the bytes of samples.csv. Invariants (calibration_procedure.hpp's contract): a refusal is
// a one-line error naming the file; an acceptance gives records whose raw wrenches are finite and
// whose markers are finite or NaN (missing), every record with the header's marker count.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "ftwire/sensing/calibration_procedure.hpp"
#include "fuzz_check.hpp"
#include "fuzz_temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ftwire::fuzz::write_temp_file("recording", ".csv", data, size);
  std::vector<ftwire::sensing::CalibrationRecord> records;
  std::optional<std::string> error;
  try {
    error = ftwire::sensing::read_calibration_csv(path, records);
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("read_calibration_csv threw: ") + e.what());
  }
  if (error) {
    FTWIRE_FUZZ_CHECK(ftwire::fuzz::one_line(*error), "error is not one line: " + *error);
    FTWIRE_FUZZ_CHECK(error->find(path) != std::string::npos, "error does not name the file: " + *error);
    return 0;
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    FTWIRE_FUZZ_CHECK(!r.raw.array().isInf().any(),
                      "infinite wrench accepted in record " + std::to_string(i));
    FTWIRE_FUZZ_CHECK(r.markers.size() == records.front().markers.size(),
                      "marker count differs in record " + std::to_string(i));
    for (const auto& m : r.markers)
      FTWIRE_FUZZ_CHECK(!m.array().isInf().any(), "infinite marker accepted in record " + std::to_string(i));
  }
  return 0;
}
