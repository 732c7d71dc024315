#pragma once
// Reading the program's output files back in tests: a file's bytes, and a CSV with a header row
// as a row of named fields (no quoting: opnavsim's CSVs carry none).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace opnavsim::test {

inline std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct CsvRow {
  std::map<std::string, std::string> field;
  double number(const std::string& key) const { return std::stod(field.at(key)); }
};

inline std::vector<CsvRow> read_csv(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');)
    header.push_back(line);
  std::vector<CsvRow> rows;
  for (std::string text; std::getline(in, text);) {
    CsvRow row;
    std::stringstream s(text);
    for (const auto& key : header) {
      std::string value;
      std::getline(s, value, ',');
      row.field[key] = value;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace opnavsim::test
