// butterworth_test.cc: the discretised second-order Butterworth against its analytic frequency
// response, and the Table 3.5 cut-off lookup.
#include "firmware/estimation/butterworth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "firmware/estimation/velocity_cutoffs.h"

namespace fw::estimation {
namespace {

constexpr double kDt = 0.001;

// Steady-state gain and phase of the filter at f_Hz, measured by driving it with a sine and
// fitting y = a sin + b cos by least squares (2x2 normal equations) after the transient.
void MeasureResponse(const BiquadCoefficients& c, double f_Hz, double* gain, double* phase_rad) {
  Butterworth2 filter;
  filter.SetCoefficients(c);
  const double w = 2.0 * std::numbers::pi * f_Hz;
  const int settle = 20000, n = 20000;
  double sss = 0.0, scc = 0.0, ssc = 0.0, sys = 0.0, syc = 0.0;
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * kDt;
    const double sn = std::sin(w * t), cs = std::cos(w * t);
    const double y = filter.Step(sn);
    if (k < settle) continue;
    sss += sn * sn;
    scc += cs * cs;
    ssc += sn * cs;
    sys += y * sn;
    syc += y * cs;
  }
  const double det = sss * scc - ssc * ssc;
  const double a_sin = (sys * scc - syc * ssc) / det, a_cos = (syc * sss - sys * ssc) / det;
  // y = A sin(wt + phi) = A cos(phi) sin + A sin(phi) cos.
  *gain = std::hypot(a_sin, a_cos);
  *phase_rad = std::atan2(a_cos, a_sin);
}

// Analytic response of the difference equation at z = e^{j w T}.
std::complex<double> Discrete(const BiquadCoefficients& c, double f_Hz) {
  const std::complex<double> zi = std::polar(1.0, -2.0 * std::numbers::pi * f_Hz * kDt);
  return (c.b0 + c.b1 * zi + c.b2 * zi * zi) / (1.0 + c.a1 * zi + c.a2 * zi * zi);
}

// Continuous Butterworth |H(j w)| = 1 / sqrt(1 + (w / wc)^4) at the bilinear frequency map
// w = (2/T) tan(pi f T), with the pre-warped wc = (2/T) tan(pi fc T).
double PrewarpedAnalyticGain(double f_Hz, double fc_Hz) {
  const double r = std::tan(std::numbers::pi * f_Hz * kDt) / std::tan(std::numbers::pi * fc_Hz * kDt);
  return 1.0 / std::sqrt(1.0 + r * r * r * r);
}

TEST(Butterworth, FrequencyResponseMatchesTheAnalyticOne) {
  for (double fc : {2.0, 5.0, 7.0, 10.0, 12.5, 15.0}) {
    BiquadCoefficients c;
    ASSERT_EQ(DesignButterworth2(fc, kDt, &c), Status::kOk);
    for (double ratio : {0.1, 0.5, 1.0, 2.0, 5.0}) {
      const double f = fc * ratio;
      double gain = 0.0, phase = 0.0;
      MeasureResponse(c, f, &gain, &phase);
      const std::complex<double> h = Discrete(c, f);
      // Simulated vs the closed-form response of the same difference equation: 1e-6 (the sine
      // fit over whole periods is exact up to the decayed transient).
      EXPECT_NEAR(gain, std::abs(h), 1e-6) << "fc " << fc << " f " << f;
      EXPECT_NEAR(phase, std::arg(h), 1e-5) << "fc " << fc << " f " << f;
      // The discretisation is the bilinear image of the continuous Butterworth: 1e-9.
      EXPECT_NEAR(std::abs(h), PrewarpedAnalyticGain(f, fc), 1e-9) << "fc " << fc << " f " << f;
      // And well below Nyquist it is the continuous filter itself: within 1 % of 1/sqrt(1+r^4).
      if (f <= 50.0) {
        const double r = f / fc;
        EXPECT_NEAR(std::abs(h), 1.0 / std::sqrt(1.0 + r * r * r * r), 0.01) << "fc " << fc << " f " << f;
      }
    }
    // -3 dB exactly at the cut-off, phase -90 degrees (second order).
    EXPECT_NEAR(std::abs(Discrete(c, fc)), 1.0 / std::numbers::sqrt2, 1e-12);
    EXPECT_NEAR(std::arg(Discrete(c, fc)), -std::numbers::pi / 2.0, 1e-9);
  }
}

TEST(Butterworth, UnitDcGainAndNoStartTransient) {
  BiquadCoefficients c;
  ASSERT_EQ(DesignButterworth2(10.0, kDt, &c), Status::kOk);
  EXPECT_NEAR((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2), 1.0, 1e-12);
  Butterworth2 f;
  f.SetCoefficients(c);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(f.Step(0.7), 0.7, 1e-12);
}

TEST(Butterworth, NonFiniteInputIsNotAbsorbed) {
  BiquadCoefficients c;
  ASSERT_EQ(DesignButterworth2(10.0, kDt, &c), Status::kOk);
  Butterworth2 f;
  f.SetCoefficients(c);
  for (int k = 0; k < 10; ++k) f.Step(1.0);
  EXPECT_EQ(f.Step(std::nan("")), f.last());
  EXPECT_TRUE(std::isfinite(f.Step(std::numeric_limits<double>::infinity())));
  EXPECT_NEAR(f.Step(1.0), 1.0, 1e-9);
}

TEST(Butterworth, RejectsBadDesigns) {
  BiquadCoefficients c;
  EXPECT_EQ(DesignButterworth2(0.0, kDt, &c), Status::kInvalidInput);
  EXPECT_EQ(DesignButterworth2(-1.0, kDt, &c), Status::kInvalidInput);
  EXPECT_EQ(DesignButterworth2(500.0, kDt, &c), Status::kInvalidInput);  // Nyquist
  EXPECT_EQ(DesignButterworth2(10.0, 0.0, &c), Status::kInvalidInput);
  EXPECT_EQ(DesignButterworth2(std::nan(""), kDt, &c), Status::kInvalidInput);
  EXPECT_EQ(c.b0, 1.0);  // identity filter on error
  EXPECT_EQ(c.a1, 0.0);
}

TEST(VelocityCutoffs, Table35ByJointName) {
  EXPECT_EQ(VelocityCutoffForJoint_Hz("back_bkz"), 10.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("neck_ry"), 2.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_leg_hpz"), 10.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_leg_hpx"), 12.5);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_leg_hpy"), 15.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_leg_kny"), 15.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_leg_aky"), 15.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_leg_akx"), 15.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_arm_shz"), 7.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_arm_shx"), 7.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_arm_ely"), 5.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_arm_elx"), 5.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_arm_wry"), 10.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("l_arm_wrx"), 10.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("r_arm_wry2"), 10.0);
  EXPECT_EQ(VelocityCutoffForJoint_Hz("something_else"), kDefaultVelocityCutoff_Hz);
  EXPECT_EQ(VelocityCutoffForJoint_Hz(nullptr), kDefaultVelocityCutoff_Hz);
}

}  // namespace
}  // namespace fw::estimation
