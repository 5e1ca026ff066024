#pragma once
/// \file cli_values.hpp
/// Strict parsing of flag values for the tools (the flags themselves go
/// through CLI11): every malformed value is a UsageError whose message names
/// the flag. Start-up code only (throws, allocates).

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace rrr::tools {

/// Bad command line: print "<program>: error: <what>" and exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses one finite double; `what` names the flag in the error.
inline double parse_number(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size()) throw UsageError(what + ": '" + text + "' is not a number");
  // strtod flags overflow (1e999) and underflow (1e-999, read as 0 or a
  // subnormal) alike; only overflow loses the value.
  if (errno == ERANGE && std::fabs(v) > 1.0) {
    throw UsageError(what + ": '" + text + "' is out of range (beyond +-1.8e308, the largest double)");
  }
  if (!std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not finite");
  return v;
}

/// Parses "a,b,c" into exactly `count` finite doubles.
inline std::vector<double> parse_list(const std::string& text, std::size_t count, const std::string& what) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (parts.size() != count) {
    throw UsageError(what + " expects " + std::to_string(count) + " comma-separated numbers, got " +
                     std::to_string(parts.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    out.push_back(parse_number(parts[i], what + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace rrr::tools
