#pragma once
// Test helper: run an executable with arguments through the shell and
// capture its exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace rrr::test {

struct Run {
  int exit_code;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline Run run_command(const std::string& exe, const std::string& args) {
  // Unique names: CTest runs test cases in parallel processes.
  static int n = 0;
  const std::string base = "run_" + std::to_string(getpid()) + "_" + std::to_string(n++);
  const std::string out = base + ".out", err = base + ".err";
  const int status = std::system((exe + " " + args + " >" + out + " 2>" + err).c_str());
  Run r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

}  // namespace rrr::test
