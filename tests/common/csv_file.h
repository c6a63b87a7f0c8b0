#pragma once
// A CSV file as the tests read it: its header line and how many rows follow.
#include <filesystem>
#include <fstream>
#include <string>

namespace set::test {

struct CsvFile {
  std::string header;
  int rows = 0;
};

inline CsvFile read_csv_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  CsvFile csv;
  std::getline(in, csv.header);
  for (std::string line; std::getline(in, line);) ++csv.rows;
  return csv;
}

}  // namespace set::test
