// qps_reader.cc: line-by-line QPS parser with errors naming the file and line.
#include "tools/qpsolve/qps_reader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "firmware/core/number_parse.h"

namespace qps {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Section { kNone, kName, kRows, kColumns, kRhs, kRanges, kBounds, kQuadobj, kObjsense, kEnd };

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> t;
  std::istringstream in(line);
  std::string w;
  while (in >> w) t.push_back(w);
  return t;
}

// A finite decimal real (fw::ParseFiniteReal: "nan", "inf" and 1e400 are refused; 1e-400, below
// the smallest double, reads as 0).
bool ParseNumber(const std::string& s, double* v) { return fw::ParseFiniteReal(s, v) == fw::Status::kOk; }

class Parser {
 public:
  Parser(const std::string& name, Model* m, std::string* error, std::string* warnings)
      : file_(name), m_(m), error_(error), warnings_(warnings) {}

  bool Run(const std::string& text) {
    *m_ = Model{};
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      for (std::size_t k = 0; k < line.size(); ++k) {
        const unsigned char c = static_cast<unsigned char>(line[k]);
        if ((c < 0x20 && c != '\t') || c == 0x7F) {
          char what[96];
          std::snprintf(what, sizeof(what), "byte 0x%02x in column %zu: not a QPS text file", c, k + 1);
          return Fail(what);
        }
      }
      if (line.empty() || line[0] == '*') continue;
      const auto t = Tokens(line);
      if (t.empty()) continue;
      const bool header = !std::isspace(static_cast<unsigned char>(line[0]));
      if (header) {
        if (!Header(t)) return false;
        if (section_ == Section::kEnd) break;
        continue;
      }
      if (!Data(t)) return false;
    }
    if (section_ != Section::kEnd) return Fail("missing ENDATA");
    if (objective_row_.empty() && m_->rows.empty() && m_->columns.empty()) return Fail("empty problem");
    return true;
  }

 private:
  bool Fail(const std::string& msg) {
    *error_ = file_ + ":" + std::to_string(line_no_) + ": " + msg;
    return false;
  }
  void Warn(const std::string& msg) {
    if (warnings_) *warnings_ += file_ + ":" + std::to_string(line_no_) + ": warning: " + msg + "\n";
  }

  bool Header(const std::vector<std::string>& t) {
    const std::string& h = t[0];
    if (!sections_seen_.insert(h == "QMATRIX" ? "QUADOBJ" : h).second) return Fail("section " + h + " given twice");
    if (h == "NAME") {
      section_ = Section::kName;
      m_->name = t.size() > 1 ? t[1] : "";
    } else if (h == "ROWS") {
      section_ = Section::kRows;
    } else if (h == "COLUMNS") {
      section_ = Section::kColumns;
    } else if (h == "RHS") {
      section_ = Section::kRhs;
    } else if (h == "RANGES") {
      section_ = Section::kRanges;
    } else if (h == "BOUNDS") {
      section_ = Section::kBounds;
    } else if (h == "QUADOBJ" || h == "QMATRIX") {
      if (h == "QMATRIX") return Fail("QMATRIX (both triangles) is not supported; use QUADOBJ");
      section_ = Section::kQuadobj;
    } else if (h == "OBJSENSE") {
      section_ = Section::kObjsense;
      if (t.size() > 1) return Sense(t[1]);
    } else if (h == "ENDATA") {
      section_ = Section::kEnd;
    } else {
      return Fail("unknown section '" + h + "'");
    }
    return true;
  }

  bool Sense(const std::string& s) {
    if (s == "MIN" || s == "MINIMIZE" || s == "MINIMISE") return true;
    return Fail("objective sense '" + s + "' is not supported (only MIN)");
  }

  int Column(const std::string& name, bool create) {
    auto it = col_index_.find(name);
    if (it != col_index_.end()) return it->second;
    if (!create) return -1;
    const int k = static_cast<int>(m_->columns.size());
    col_index_[name] = k;
    m_->columns.push_back(name);
    m_->c.push_back(0.0);
    m_->lower.push_back(0.0);
    m_->upper.push_back(kInf);
    return k;
  }

  // Row index >= 0, kObjective for the objective, kFree for other N rows, kUnknown otherwise.
  static constexpr int kObjective = -1, kFree = -2, kUnknown = -3;
  int RowIndex(const std::string& name) const {
    if (name == objective_row_) return kObjective;
    auto it = row_index_.find(name);
    if (it != row_index_.end()) return it->second;
    if (free_rows_.count(name)) return kFree;
    return kUnknown;
  }

  bool Data(const std::vector<std::string>& t) {
    switch (section_) {
      case Section::kNone:
      case Section::kName:
        return Fail("data line before the ROWS section");
      case Section::kEnd:
        return true;
      case Section::kObjsense:
        return Sense(t[0]);
      case Section::kRows: {
        if (t.size() != 2) return Fail("ROWS line needs 'type name'");
        const std::string& type = t[0];
        const std::string& name = t[1];
        if (row_index_.count(name) || name == objective_row_ || free_rows_.count(name)) {
          return Fail("duplicate row '" + name + "'");
        }
        if (type == "N") {
          if (objective_row_.empty()) {
            objective_row_ = name;
          } else {
            free_rows_[name] = 1;
            Warn("extra free row '" + name + "' ignored");
          }
        } else if (type == "E" || type == "L" || type == "G") {
          row_index_[name] = static_cast<int>(m_->rows.size());
          Row r;
          r.name = name;
          r.type = type[0];
          m_->rows.push_back(r);
        } else {
          return Fail("unknown row type '" + type + "'");
        }
        return true;
      }
      case Section::kColumns: {
        if (t.size() >= 2 && (t[1] == "'MARKER'" || t[1] == "MARKER")) {
          return Fail("integer MARKER lines are not supported (continuous QP only)");
        }
        if (t.size() != 3 && t.size() != 5) return Fail("COLUMNS line needs 'column row value [row value]'");
        const int col = Column(t[0], true);
        for (std::size_t k = 1; k + 1 < t.size(); k += 2) {
          double v;
          if (!ParseNumber(t[k + 1], &v)) return Fail("bad number '" + t[k + 1] + "'");
          const int r = RowIndex(t[k]);
          if (r == kUnknown) return Fail("unknown row '" + t[k] + "'");
          if (!entries_seen_.insert(t[0] + '\n' + t[k]).second) {
            return Fail("COLUMNS entry (" + t[0] + ", " + t[k] + ") given twice (entries are not summed)");
          }
          if (r == kObjective) {
            m_->c[col] += v;
          } else if (r >= 0) {
            m_->rows[r].coefficients.emplace_back(col, v);
          }
        }
        return true;
      }
      case Section::kRhs:
      case Section::kRanges: {
        const bool rhs = section_ == Section::kRhs;
        // [set] row value [row value]: an odd count has the set name first.
        const std::size_t first = t.size() % 2 == 1 ? 1 : 0;
        if (t.size() < 2 || t.size() > 5 || (t.size() - first) % 2 != 0) {
          return Fail(std::string(rhs ? "RHS" : "RANGES") + " line needs '[set] row value [row value]'");
        }
        for (std::size_t k = first; k + 1 < t.size(); k += 2) {
          double v;
          if (!ParseNumber(t[k + 1], &v)) return Fail("bad number '" + t[k + 1] + "'");
          const int r = RowIndex(t[k]);
          if (r == kUnknown) return Fail("unknown row '" + t[k] + "'");
          if (!(rhs ? rhs_seen_ : ranges_seen_).insert(t[k]).second) {
            return Fail(std::string(rhs ? "RHS" : "RANGES") + " entry for row '" + t[k] + "' given twice");
          }
          if (r == kObjective) {
            if (!rhs) return Fail("RANGES on the objective row");
            m_->constant = -v;
          } else if (r >= 0) {
            if (rhs) {
              m_->rows[r].rhs = v;
            } else {
              m_->rows[r].has_range = true;
              m_->rows[r].range = v;
            }
          }
        }
        return true;
      }
      case Section::kBounds:
        return Bound(t);
      case Section::kQuadobj: {
        if (t.size() != 3) return Fail("QUADOBJ line needs 'column column value'");
        const int a = Column(t[0], false);
        const int b = Column(t[1], false);
        if (a < 0) return Fail("unknown column '" + t[0] + "'");
        if (b < 0) return Fail("unknown column '" + t[1] + "'");
        double v;
        if (!ParseNumber(t[2], &v)) return Fail("bad number '" + t[2] + "'");
        QEntry e{std::max(a, b), std::min(a, b), v};
        const long long key = static_cast<long long>(e.row) * 1000003LL + e.col;
        if (q_seen_.count(key)) {
          return Fail("QUADOBJ entry (" + t[0] + ", " + t[1] +
                      ") given twice: list each off-diagonal pair once (one triangle)");
        }
        q_seen_[key] = 1;
        m_->q.push_back(e);
        return true;
      }
    }
    return true;
  }

  bool Bound(const std::vector<std::string>& t) {
    const std::string& type = t[0];
    const bool valued = type == "UP" || type == "LO" || type == "FX" || type == "LI" || type == "UI" || type == "SC";
    const bool unvalued = type == "FR" || type == "MI" || type == "PL" || type == "BV";
    if (!valued && !unvalued) return Fail("unknown bound type '" + type + "'");
    if (type == "BV" || type == "LI" || type == "UI" || type == "SC") {
      return Fail("bound type '" + type + "' (integer/semi-continuous) is not supported");
    }
    // type [set] column [value]
    const std::size_t need = valued ? 3 : 2;
    if (t.size() != need && t.size() != need + 1) return Fail("BOUNDS line has the wrong number of fields");
    const std::size_t col_pos = t.size() == need + 1 ? 2 : 1;
    const int col = Column(t[col_pos], false);
    if (col < 0) return Fail("unknown column '" + t[col_pos] + "'");
    if (!bounds_seen_.insert(type + '\n' + t[col_pos]).second) {
      return Fail(type + " bound on '" + t[col_pos] + "' given twice");
    }
    double v = 0.0;
    if (valued && !ParseNumber(t.back(), &v)) return Fail("bad number '" + t.back() + "'");
    double& lo = m_->lower[col];
    double& up = m_->upper[col];
    if (type == "UP") {
      if (v < 0.0 && lo == 0.0) {
        lo = -kInf;
        Warn("negative UP bound on '" + t[col_pos] + "' with lower bound 0: lower bound set to -inf");
      }
      up = v;
    } else if (type == "LO") {
      lo = v;
    } else if (type == "FX") {
      lo = v;
      up = v;
    } else if (type == "FR") {
      lo = -kInf;
      up = kInf;
    } else if (type == "MI") {
      lo = -kInf;
    } else if (type == "PL") {
      up = kInf;
    }
    return true;
  }

  std::string file_;
  Model* m_;
  std::string* error_;
  std::string* warnings_;
  int line_no_ = 0;
  Section section_ = Section::kNone;
  std::string objective_row_;
  std::map<std::string, int> row_index_;
  std::map<std::string, int> free_rows_;
  std::map<std::string, int> col_index_;
  std::map<long long, int> q_seen_;
  std::set<std::string> sections_seen_, entries_seen_, rhs_seen_, ranges_seen_, bounds_seen_;
};

}  // namespace

// MPS range rules: E row with R >= 0: [rhs, rhs + R], R < 0: [rhs + R, rhs]; L row: [rhs - |R|,
// rhs]; G row: [rhs, rhs + |R|].
double Row::Lo() const {
  switch (type) {
    case 'E': return has_range && range < 0.0 ? rhs + range : rhs;
    case 'L': return has_range ? rhs - std::abs(range) : -kInf;
    case 'G': return rhs;
  }
  return -kInf;
}
double Row::Hi() const {
  switch (type) {
    case 'E': return has_range && range > 0.0 ? rhs + range : rhs;
    case 'L': return rhs;
    case 'G': return has_range ? rhs + std::abs(range) : kInf;
  }
  return kInf;
}

bool ParseQps(const std::string& text, const std::string& name, Model* model, std::string* error,
              std::string* warnings) {
  Parser p(name, model, error, warnings);
  return p.Run(text);
}

bool ReadQps(const std::string& path, Model* model, std::string* error, std::string* warnings) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": a directory, not a QPS file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open file";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseQps(ss.str(), path, model, error, warnings);
}

}  // namespace qps
