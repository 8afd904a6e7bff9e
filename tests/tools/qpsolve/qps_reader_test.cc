// qps_reader_test.cc: QPS parsing rules (RANGES, BOUNDS, QUADOBJ triangle, objective constant,
// NAME), errors naming the line, capacity rejection, and the HS set solved with KKT checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "firmware/qp/qp_solver.h"
#include "tools/qpsolve/qp_kkt.h"
#include "tools/qpsolve/qps_reader.h"
#include "tools/qpsolve/qps_to_problem.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Problem = fw::qp::Problem<32, 16, 64>;

std::string Error(const std::string& text) {
  qps::Model m;
  std::string err, warn;
  EXPECT_FALSE(qps::ParseQps(text, "t.qps", &m, &err, &warn));
  return err;
}

TEST(QpsReader, RangesBoundsTriangleAndConstant) {
  const std::string text =
      "NAME  SOMETHING_ELSE\n"
      "ROWS\n N COST\n E EQ\n L LE\n G GE\n E ER\n E EN\n N FREE\n"
      "COLUMNS\n"
      "    A  COST  1.5  EQ  1\n    A  LE  2  GE  3\n    A  ER  1  EN  1\n"
      "    B  COST -2    FREE 9\n    B  LE  1\n"
      "RHS\n    RHS COST -4.25  EQ 1\n    LE 5  GE 2\n    ER 3  EN 3\n"  // a line without set name
      "RANGES\n    RNG LE 2  GE -3\n    RNG ER 4  EN -4\n"
      "BOUNDS\n UP BND A 4\n MI BND B\n UP BND B -1\n FR C\n"  // C unknown: must fail below
      "ENDATA\n";
  EXPECT_NE(Error(text).find("t.qps:27: unknown column 'C'"), std::string::npos) << Error(text);
  std::string ok_text = text;
  ok_text.replace(ok_text.find(" FR C\n"), 6, " LO BND A -2\n");
  qps::Model m;
  std::string err, warn;
  ASSERT_TRUE(qps::ParseQps(ok_text + "", "t.qps", &m, &err, &warn)) << err;
  EXPECT_EQ(m.name, "SOMETHING_ELSE");
  EXPECT_EQ(m.columns.size(), 2u);
  EXPECT_EQ(m.constant, 4.25);  // objective RHS is minus the constant
  EXPECT_EQ(m.c[0], 1.5);
  EXPECT_EQ(m.c[1], -2.0);
  ASSERT_EQ(m.rows.size(), 5u);  // the second N row is dropped
  EXPECT_EQ(m.rows[0].Lo(), 1.0);
  EXPECT_EQ(m.rows[0].Hi(), 1.0);
  EXPECT_EQ(m.rows[1].Lo(), 3.0);  // L, R = 2: [rhs - |R|, rhs]
  EXPECT_EQ(m.rows[1].Hi(), 5.0);
  EXPECT_EQ(m.rows[2].Lo(), 2.0);  // G, R = -3: [rhs, rhs + |R|]
  EXPECT_EQ(m.rows[2].Hi(), 5.0);
  EXPECT_EQ(m.rows[3].Lo(), 3.0);  // E, R = 4 > 0: [rhs, rhs + R]
  EXPECT_EQ(m.rows[3].Hi(), 7.0);
  EXPECT_EQ(m.rows[4].Lo(), -1.0);  // E, R = -4 < 0: [rhs + R, rhs]
  EXPECT_EQ(m.rows[4].Hi(), 3.0);
  EXPECT_EQ(m.lower[0], -2.0);
  EXPECT_EQ(m.upper[0], 4.0);
  EXPECT_EQ(m.lower[1], -kInf);
  EXPECT_EQ(m.upper[1], -1.0);
  const qps::Sizes s = qps::CountSizes(m);
  EXPECT_EQ(s.me, 1);
  EXPECT_EQ(s.mi, 8);
}

TEST(QpsReader, NegativeUpperBoundWithZeroLowerWarnsAndFrees) {
  qps::Model m;
  std::string err, warn;
  ASSERT_TRUE(qps::ParseQps("NAME\nROWS\n N O\nCOLUMNS\n X O 1\nBOUNDS\n UP B X -3\nENDATA\n", "w.qps", &m, &err,
                            &warn))
      << err;
  EXPECT_EQ(m.lower[0], -kInf);
  EXPECT_EQ(m.upper[0], -3.0);
  EXPECT_NE(warn.find("w.qps:7: warning"), std::string::npos) << warn;
}

TEST(QpsReader, ErrorsNameTheLine) {
  const std::string head = "NAME X\nROWS\n N OBJ\n G C1\nCOLUMNS\n    X1 C1 1.0\n";
  EXPECT_NE(Error(head + "    X2 C9 1.0\nENDATA\n").find("t.qps:7: unknown row 'C9'"), std::string::npos);
  EXPECT_NE(Error(head + "    X2 C1 abc\nENDATA\n").find("t.qps:7: bad number 'abc'"), std::string::npos);
  EXPECT_NE(Error(head + "QUADOBJ\n X1 X1 1\n X1 X1 2\nENDATA\n").find("t.qps:9: QUADOBJ entry"), std::string::npos);
  EXPECT_NE(Error(head + "BOUNDS\n BV B X1\nENDATA\n").find("t.qps:8: bound type 'BV'"), std::string::npos);
  EXPECT_NE(Error(head + "BOUNDS\n XX B X1 1\nENDATA\n").find("t.qps:8: unknown bound type"), std::string::npos);
  EXPECT_NE(Error(head + "FOO\nENDATA\n").find("t.qps:7: unknown section 'FOO'"), std::string::npos);
  EXPECT_NE(Error(head).find("missing ENDATA"), std::string::npos);
  EXPECT_NE(Error(head + "    M 'MARKER' 'INTORG'\nENDATA\n").find("t.qps:7: integer MARKER"), std::string::npos);
  EXPECT_NE(Error("NAME X\nROWS\n Q OBJ\nENDATA\n").find("t.qps:3: unknown row type 'Q'"), std::string::npos);
  EXPECT_NE(Error("NAME X\nOBJSENSE\n    MAX\nENDATA\n").find("t.qps:3: objective sense 'MAX'"), std::string::npos);
}

// Issue 17 items 12 and 14: duplicates were summed (2x >= 1 instead of x >= 1) or overwrote,
// repeated sections were accepted, binary bytes were echoed as a section name, and 1e-400 was a
// bad number. Each case below was accepted (or misreported) before.
TEST(QpsReader, DuplicatesRepeatedSectionsAndBinaryBytesAreRefused) {
  const std::string head = "NAME X\nROWS\n N OBJ\n G C1\nCOLUMNS\n    X1 C1 1.0\n";
  const struct {
    std::string text;
    const char* message;
  } cases[] = {
      {head + "    X1 C1 1.0\nENDATA\n", "t.qps:7: COLUMNS entry (X1, C1) given twice (entries are not summed)"},
      {head + "    X1 OBJ 1.0 OBJ 2.0\nENDATA\n", "t.qps:7: COLUMNS entry (X1, OBJ) given twice"},
      {head + "RHS\n    RHS C1 1.0\n    RHS C1 4.0\nENDATA\n", "t.qps:9: RHS entry for row 'C1' given twice"},
      {head + "RHS\n    RHS OBJ 1.0 OBJ 2.0\nENDATA\n", "t.qps:8: RHS entry for row 'OBJ' given twice"},
      {head + "RANGES\n    R C1 1.0\n    R C1 2.0\nENDATA\n", "t.qps:9: RANGES entry for row 'C1' given twice"},
      {head + "BOUNDS\n UP B X1 1\n UP B X1 2\nENDATA\n", "t.qps:9: UP bound on 'X1' given twice"},
      {head + "ROWS\n E C2\nENDATA\n", "t.qps:7: section ROWS given twice"},
      {head + "QUADOBJ\n X1 X1 1\nQUADOBJ\n X1 X1 1\nENDATA\n", "t.qps:9: section QUADOBJ given twice"},
      {head + "   X2 C1 1\x01\nENDATA\n", "t.qps:7: byte 0x01 in column 11: not a QPS text file"},
      {std::string("NAME X\n\0ROWS\n", 13), "t.qps:2: byte 0x00 in column 1: not a QPS text file"},
  };
  for (const auto& c : cases) {
    const std::string e = Error(c.text);
    EXPECT_NE(e.find(c.message), std::string::npos) << "got: " << e << "\nwant: " << c.message;
  }
  // Different bound types on one column stay allowed (FR then UP: (-inf, 3]).
  qps::Model m;
  std::string err, warn;
  ASSERT_TRUE(qps::ParseQps(head + "BOUNDS\n FR B X1\n UP B X1 3\nENDATA\n", "t.qps", &m, &err, &warn)) << err;
  EXPECT_EQ(m.upper[0], 3.0);
  // Below the smallest double: zero, not a bad number.
  ASSERT_TRUE(qps::ParseQps(head + "    X2 C1 1e-400\nENDATA\n", "t.qps", &m, &err, &warn)) << err;
  EXPECT_EQ(m.rows[0].coefficients.back().second, 0.0);
  EXPECT_NE(Error(head + "    X2 C1 1e400\nENDATA\n").find("bad number '1e400'"), std::string::npos);
  EXPECT_NE(Error(head + "    X2 C1 nan\nENDATA\n").find("bad number 'nan'"), std::string::npos);
  EXPECT_FALSE(qps::ReadQps("tests/tools/qpsolve/hs", &m, &err, &warn));
  EXPECT_EQ(err, "tests/tools/qpsolve/hs: a directory, not a QPS file");
}

TEST(QpsReader, TooLargeForCapacityIsRejectedNotTruncated) {
  std::string text = "NAME\nROWS\n N O\nCOLUMNS\n";
  for (int i = 0; i < 33; ++i) text += " X" + std::to_string(i) + " O 1\n";
  text += "ENDATA\n";
  qps::Model m;
  std::string err, warn;
  ASSERT_TRUE(qps::ParseQps(text, "big.qps", &m, &err, &warn)) << err;
  static Problem p;
  EXPECT_FALSE(qps::ToProblem(m, &p, &err));
  EXPECT_NE(err.find("needs 33 variables"), std::string::npos) << err;
}

struct HsCase {
  const char* file;
  double objective;  // published optimum (Hock & Schittkowski 1981; Maros & Meszaros 1999)
  int n, me, mi;
};

class HsSet : public testing::TestWithParam<HsCase> {};

TEST_P(HsSet, SolvesToPublishedObjectiveWithKktResiduals) {
  const HsCase c = GetParam();
  qps::Model m;
  std::string err, warn;
  ASSERT_TRUE(qps::ReadQps(std::string("tests/tools/qpsolve/hs/") + c.file, &m, &err, &warn)) << err;
  static Problem p;
  ASSERT_TRUE(qps::ToProblem(m, &p, &err)) << err;
  EXPECT_EQ(p.n, c.n);
  EXPECT_EQ(p.me, c.me);
  EXPECT_EQ(p.mi, c.mi);
  static fw::qp::Solver<32, 16, 64> solver;
  fw::qp::Result<32, 16, 64> r;
  fw::qp::Options o;
  solver.Reset();
  fw::Status s = solver.Solve(p, o, &r);
  if (s == fw::Status::kNotPositiveDefinite) {  // semi-definite Q: proximal regularisation
    o.regularization = 1e-7;
    s = solver.Solve(p, o, &r);
  }
  ASSERT_EQ(s, fw::Status::kOk) << fw::StatusName(s);
  EXPECT_LE(std::abs(r.objective - c.objective), 1e-6 * std::max(1.0, std::abs(c.objective)))
      << c.file << " objective " << r.objective;
  const qp_kkt::Residuals k = qp_kkt::Compute(p, r);
  EXPECT_LT(k.primal, 1e-9) << "feasibility";
  EXPECT_LT(k.stationarity, 1e-8);
  EXPECT_LT(k.dual, 1e-12);
  EXPECT_LT(k.complementarity, 1e-8);
  // Feasibility checked directly against the file's rows and bounds too.
  for (const qps::Row& row : m.rows) {
    double ax = 0.0;
    for (const auto& [col, v] : row.coefficients) ax += v * r.x[col];
    EXPECT_GE(ax, row.Lo() - 1e-9 * (1 + std::abs(row.Lo()))) << row.name;
    EXPECT_LE(ax, row.Hi() + 1e-9 * (1 + std::abs(row.Hi()))) << row.name;
  }
  for (int j = 0; j < p.n; ++j) {
    EXPECT_GE(r.x[j], m.lower[j] - 1e-9);
    EXPECT_LE(r.x[j], m.upper[j] + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(MarosMeszarosHs, HsSet,
                         testing::Values(HsCase{"hs21.qps", -99.96, 2, 0, 1}, HsCase{"hs35.qps", 0.1111111, 3, 0, 1},
                                         HsCase{"hs35mod.qps", 0.25, 3, 0, 1}, HsCase{"hs51.qps", 0.0, 5, 3, 0},
                                         HsCase{"hs52.qps", 5.32664756, 5, 3, 0},
                                         HsCase{"hs53.qps", 4.09302326, 5, 3, 0},
                                         HsCase{"hs76.qps", -4.68181818, 4, 0, 3},
                                         HsCase{"hs118.qps", 664.820452, 15, 0, 29},
                                         HsCase{"zecevic2.qps", -4.125, 2, 0, 2}));

}  // namespace
