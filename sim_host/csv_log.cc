// csv_log.cc: buffered CSV writing.
#include "sim_host/csv_log.h"

#include <cerrno>
#include <cstring>

namespace fw::sim {

CsvLog::~CsvLog() { Close(); }

bool CsvLog::Open(const std::string& path, const std::vector<std::string>& columns, int precision,
                  std::string* error) {
  Close();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    *error = "cannot write log " + path + ": " + std::strerror(errno);
    return false;
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  num_columns_ = columns.size();
  precision_ = precision;
  failed_ = false;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    std::fputs(columns[i].c_str(), file_);
    std::fputc(i + 1 < columns.size() ? ',' : '\n', file_);
  }
  line_.resize(32 * (num_columns_ + 1));
  return true;
}

void CsvLog::Row(const std::vector<double>& values) {
  if (file_ == nullptr) return;
  std::size_t n = 0;
  for (std::size_t i = 0; i < num_columns_; ++i) {
    if (i < values.size()) {
      const int w = std::snprintf(line_.data() + n, line_.size() - n, "%.*g", precision_, values[i]);
      if (w > 0) n += static_cast<std::size_t>(w);
    }
    line_[n++] = i + 1 < num_columns_ ? ',' : '\n';
  }
  if (std::fwrite(line_.data(), 1, n, file_) != n) failed_ = true;
}

bool CsvLog::Close() {
  if (file_ == nullptr) return !failed_;
  if (std::fclose(file_) != 0) failed_ = true;
  file_ = nullptr;
  return !failed_;
}

}  // namespace fw::sim
