#pragma once
// Test helper: the numeric rows of a CSV with one header line (a trace).
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace rrr::test {

inline std::vector<std::vector<double>> read_csv_rows(std::istream& in) {
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

inline std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  return read_csv_rows(in);
}

}  // namespace rrr::test
