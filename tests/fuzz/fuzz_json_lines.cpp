// Fuzz harness: the JSON-lines requests of `ftwire model forward|shoot|fit` and `ftwire sim
// equilibrium`, through the loop the CLI runs (serve_json_lines, services/cli/commands/
// json_requests.hpp) with the CLI's own handlers (model.cpp, sim.cpp compiled in).
//
// Input: the first line names the subcommand ("forward", "shoot", "fit" or "equilibrium"; any
// other first line picks one from its bytes), the rest is what the CLI reads on stdin.
// Invariants: one answer line per non-blank input line, each a JSON object in valid UTF-8
// (json::parse is strict), either {"error": non-empty one-line string} or a result without
// "error" and without null (non-finite) numbers; exit code 2 exactly when a line got an error.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>

#include "command_registry.hpp"
#include "fuzz_check.hpp"
#include "json_requests.hpp"

namespace ftwire::cli {
// model.cpp and sim.cpp register their subcommands here (main.cpp is not linked).
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}
}  // namespace ftwire::cli

namespace {

using nlohmann::json;

bool has_null(const json& j) {
  if (j.is_null()) return true;
  if (j.is_structured()) {
    for (const auto& v : j)
      if (has_null(v)) return true;
  }
  return false;
}

ftwire::cli::JsonHandler pick(std::string_view head) {
  static constexpr std::string_view kModel[] = {"forward", "shoot", "fit"};
  if (head == "equilibrium") return ftwire::cli::sim_handler(head);
  for (std::string_view m : kModel)
    if (head == m) return ftwire::cli::model_handler(head);
  unsigned h = 0;
  for (char c : head) h = h * 31U + static_cast<unsigned char>(c);
  const unsigned k = h % 4U;
  return k == 3U ? ftwire::cli::sim_handler("equilibrium") : ftwire::cli::model_handler(kModel[k]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = text.find('\n');
  const std::string_view head = text.substr(0, nl);
  const std::string body(nl == std::string_view::npos ? std::string_view() : text.substr(nl + 1));
  const ftwire::cli::JsonHandler handler = pick(head);
  FTWIRE_FUZZ_CHECK(static_cast<bool>(handler), "no handler for the subcommand");

  std::istringstream in(body);
  std::ostringstream out;
  const int rc = ftwire::cli::serve_json_lines(handler, in, out);

  // The lines the loop must answer (std::getline's split, blank lines skipped).
  std::size_t expected = 0;
  {
    std::istringstream again(body);
    std::string line;
    while (std::getline(again, line))
      if (!ftwire::cli::blank_json_line(line)) ++expected;
  }
  std::istringstream answers(out.str());
  std::string line;
  std::size_t n = 0;
  bool any_error = false;
  while (std::getline(answers, line)) {
    ++n;
    json a;
    try {
      a = json::parse(line);  // throws on bytes that are not UTF-8
    } catch (const json::exception& e) {
      FTWIRE_FUZZ_CHECK(false, "answer " + std::to_string(n) + " is not valid JSON: " + e.what());
    }
    FTWIRE_FUZZ_CHECK(a.is_object(), "answer " + std::to_string(n) + " is not an object");
    if (a.contains("error")) {
      any_error = true;
      FTWIRE_FUZZ_CHECK(a.size() == 1 && a.at("error").is_string(), "error answer: " + line);
      const std::string msg = a.at("error").get<std::string>();
      FTWIRE_FUZZ_CHECK(!msg.empty() && msg.find('\n') == std::string::npos, "error message: " + line);
    } else {
      FTWIRE_FUZZ_CHECK(!has_null(a), "result holds null (non-finite number): " + line.substr(0, 200));
    }
  }
  FTWIRE_FUZZ_CHECK(n == expected,
                    std::to_string(expected) + " lines to answer, " + std::to_string(n) + " answers");
  FTWIRE_FUZZ_CHECK(rc == (any_error ? 2 : 0), "exit code " + std::to_string(rc));
  return 0;
}
