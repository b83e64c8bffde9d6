#pragma once
/// @file One JSON-lines request → one answer line, for `ftwire model forward|shoot|fit` and
/// `ftwire sim equilibrium`, and the read–answer loop over a stream. Usable without the CLI: the
/// fuzz harness tests/fuzz/fuzz_json_lines.cpp drives answer_json_line with the same handlers.
///
/// Contract: every non-blank input line gets exactly one output line, in order, whatever bytes
/// it holds. The output line is a JSON object in valid UTF-8 (bytes of the input that are not
/// UTF-8 and reach an error message are replaced by U+FFFD); a line that is not a JSON object,
/// whose handler throws, or whose answer would hold a non-finite number is answered by
/// {"error": "..."} (one line), and the next lines are still answered.
#include <cmath>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace ftwire::cli {

/// A request object → its answer; throws std::exception (std::invalid_argument for a bad request).
using JsonHandler = std::function<nlohmann::json(const nlohmann::json&)>;

/// The handler of `ftwire model <sub>` (forward, shoot, fit); empty for any other name.
JsonHandler model_handler(std::string_view sub);
/// The handler of `ftwire sim <sub>` (equilibrium); empty for any other name.
JsonHandler sim_handler(std::string_view sub);

/// True for a line the loop skips (only spaces, tabs and carriage returns).
inline bool blank_json_line(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

/// True when every number in `j` is finite (nlohmann::json would write NaN and ±∞ as null).
inline bool all_finite(const nlohmann::json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& v : j)
      if (!all_finite(v)) return false;
  }
  return true;
}

struct LineAnswer {
  std::string text;    ///< one line of JSON, valid UTF-8, no newline
  bool error = false;  ///< the line was answered by {"error": ...}
};

/// Answers one input line with `handler`. Never throws (short of running out of memory while
/// writing the answer).
inline LineAnswer answer_json_line(const JsonHandler& handler, std::string_view line) {
  using nlohmann::json;
  json answer;
  bool error = true;
  try {
    const json request = json::parse(line);
    if (!request.is_object()) throw std::invalid_argument("each line must be a JSON object");
    answer = handler(request);
    if (!answer.is_object()) throw std::logic_error("the answer is not a JSON object");
    if (!all_finite(answer))
      throw std::runtime_error("the result holds a non-finite number (input out of the model's range?)");
    error = answer.contains("error");
  } catch (const json::exception& e) {
    answer = json{{"error", std::string("bad JSON: ") + e.what()}};
  } catch (const std::exception& e) {
    answer = json{{"error", e.what()}};
  } catch (...) {
    answer = json{{"error", "internal error"}};
  }
  // Parse errors quote the bytes last read, which may not be UTF-8: replace those instead of
  // letting dump() throw (type_error.316), which used to end the program.
  return {answer.dump(-1, ' ', false, json::error_handler_t::replace), error};
}

/// Answers every non-blank line of `in` on one line of `out`, in order (flushed per line).
/// Returns 0, or 2 if any line was answered with an error.
inline int serve_json_lines(const JsonHandler& handler, std::istream& in = std::cin,
                            std::ostream& out = std::cout) {
  std::string line;
  bool any_error = false;
  while (std::getline(in, line)) {
    if (blank_json_line(line)) continue;
    const LineAnswer a = answer_json_line(handler, line);
    any_error = any_error || a.error;
    out << a.text << '\n' << std::flush;
  }
  return any_error ? 2 : 0;
}

}  // namespace ftwire::cli
