// qps_reader.h: reads a QP in QPS format (free MPS with QUADOBJ, as in the Maros-Meszaros set).
//
// Accepted sections: NAME, ROWS (N/E/L/G; the first N row is the objective, later ones are
// dropped), COLUMNS, RHS, RANGES, BOUNDS (UP LO FX FR MI PL BV... see ReadQps), QUADOBJ (one
// triangle of the symmetric Q: each off-diagonal pair is listed once), OBJSENSE (MIN only),
// ENDATA. Names are whitespace-free tokens; RHS/RANGES/BOUNDS set names may be omitted. The
// objective is 0.5 x'Qx + c'x + constant, where the RHS of the objective row is -constant.
#pragma once

#include <string>
#include <vector>

namespace qps {

struct Row {
  std::string name;
  char type = 'E';  // 'E', 'L', 'G'
  std::vector<std::pair<int, double>> coefficients;  // (column, value)
  double rhs = 0.0;
  bool has_range = false;
  double range = 0.0;
  // Row activity interval [lo, hi] after RHS and RANGES (MPS rules); +-inf when open.
  double Lo() const;
  double Hi() const;
};

struct QEntry {
  int row = 0, col = 0;  // row >= col (stored in the lower triangle)
  double value = 0.0;
};

struct Model {
  std::string name;  // from the NAME line (need not match the file name)
  std::vector<std::string> columns;
  std::vector<double> c;  // linear objective
  double constant = 0.0;  // objective constant (= -RHS of the objective row)
  std::vector<QEntry> q;  // lower-triangle entries of Q
  std::vector<Row> rows;
  std::vector<double> lower, upper;  // default 0 and +inf
};

// Reads path into *model. On failure returns false with *error = "path:line: message".
// Bounds: UP (upper; a negative UP with lower still 0 also sets lower = -inf, as CPLEX and the
// original MPS readers do, with a warning line in *warnings), LO, FX, FR, MI (lower = -inf),
// PL (upper = +inf), BV (binary: rejected, integer variables are not supported), LI/UI/SC
// (rejected). Integer MARKER lines are rejected.
bool ReadQps(const std::string& path, Model* model, std::string* error, std::string* warnings);

// Same, from text already in memory (name is used in messages).
bool ParseQps(const std::string& text, const std::string& name, Model* model, std::string* error,
              std::string* warnings);

}  // namespace qps
