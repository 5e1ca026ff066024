#pragma once
// Test helper: a command-line tool refuses `args` with exit code 2, nothing
// on stdout, and one line on stderr that contains `needle`.
#include <catch2/catch.hpp>
#include <algorithm>
#include <string>

#include "run_command.hpp"

namespace rrr::test {

inline void check_usage_error(const std::string& exe, const std::string& args, const std::string& needle) {
  const Run r = run_command(exe, args);
  INFO(args << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

}  // namespace rrr::test
