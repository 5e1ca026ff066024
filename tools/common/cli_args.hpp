#pragma once
/// \file cli_args.hpp
/// Small, strict command-line helpers shared by the executables: every
/// malformed value becomes a UsageError whose message names the flag.
/// Start-up code only (throws, allocates).

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rrr::cli {

/// Bad command line: print "<program>: error: <what>" and exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses one finite double; `what` names the flag in the error.
double parse_number(const std::string& text, const std::string& what);

/// Parses a non-negative integer.
long long parse_count(const std::string& text, const std::string& what);

/// Parses "a,b,c" into exactly `count` finite doubles.
std::vector<double> parse_list(const std::string& text, std::size_t count, const std::string& what);

/// "--flag value" pairs after the command word. Flags listed in `switches`
/// take no value. Unknown flags, repeated flags and missing values are errors.
class FlagSet {
 public:
  FlagSet(int argc, char** argv, int first, const std::vector<std::string>& valued,
          const std::vector<std::string>& switches = {});
  bool has(const std::string& flag) const { return values_.count(flag) != 0; }
  /// The value of a flag that must be present.
  const std::string& required(const std::string& flag) const;
  /// The value of an optional flag, or `fallback`.
  std::string get(const std::string& flag, const std::string& fallback) const;

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace rrr::cli
