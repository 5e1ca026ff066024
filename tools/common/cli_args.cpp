#include "cli_args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace rrr::cli {

double parse_number(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || errno == ERANGE) {
    throw UsageError(what + ": '" + text + "' is not a number");
  }
  if (!std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not finite");
  return v;
}

long long parse_count(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || v < 0) {
    throw UsageError(what + ": '" + text + "' is not a non-negative integer");
  }
  return v;
}

std::vector<double> parse_list(const std::string& text, std::size_t count, const std::string& what) {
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

FlagSet::FlagSet(int argc, char** argv, int first, const std::vector<std::string>& valued,
                 const std::vector<std::string>& switches) {
  auto known = [](const std::vector<std::string>& list, const std::string& f) {
    return std::find(list.begin(), list.end(), f) != list.end();
  };
  for (int i = first; i < argc; ++i) {
    std::string flag = argv[i];
    std::string value;
    bool inline_value = false;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
      inline_value = true;
    }
    if (known(switches, flag)) {
      if (inline_value) throw UsageError(flag + " takes no value");
      value = "1";
    } else if (known(valued, flag)) {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError(flag + " needs a value");
        value = argv[++i];
      }
    } else {
      throw UsageError("unknown flag '" + flag + "'");
    }
    if (values_.count(flag)) throw UsageError(flag + " given twice");
    values_[flag] = value;
  }
}

const std::string& FlagSet::required(const std::string& flag) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) throw UsageError("missing required flag " + flag);
  return it->second;
}

std::string FlagSet::get(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

}  // namespace rrr::cli
