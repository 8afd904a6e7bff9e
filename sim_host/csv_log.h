// csv_log.h: a CSV writer with a fixed column set and a fixed number format (bit-identical
// output for identical values).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace fw::sim {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Opens (truncates) path and writes the header; false with *error when it cannot.
  bool Open(const std::string& path, const std::vector<std::string>& columns, int precision, std::string* error);
  bool is_open() const { return file_ != nullptr; }
  std::size_t num_columns() const { return num_columns_; }
  // Appends one row; values.size() must equal num_columns() (extra values are ignored, missing
  // ones written empty). Numbers are printed with %.{precision}g.
  void Row(const std::vector<double>& values);
  // Flushes and closes; false when a write failed.
  bool Close();

 private:
  std::FILE* file_ = nullptr;
  std::size_t num_columns_ = 0;
  int precision_ = 9;
  bool failed_ = false;
  std::vector<char> line_;
};

}  // namespace fw::sim
