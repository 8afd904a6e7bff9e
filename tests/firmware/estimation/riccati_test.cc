// riccati_test.cc: the steady-state Kalman gains (doubling solver) against closed forms, the plain
// Riccati recursion and the stationarity conditions of the filter equations.
#include "firmware/estimation/steady_state_kalman.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "firmware/estimation/com_offset_estimator.h"
#include "firmware/estimation/pelvis_kalman_filter.h"

namespace fw::estimation {
namespace {

// Residual of the filter Riccati equation at P (prior): P - (F P+ F' + Q), P+ = (I - K H) P.
template <int N, int M>
double RiccatiResidual(const Mat<N, N>& f, const Mat<M, N>& h, const Mat<N, N>& q, const Mat<M, M>& r,
                       const SteadyStateKalman<N, M>& s) {
  const Mat<M, M> innov = h * s.prior_cov * h.transpose() + r;
  const Mat<N, M> k = s.prior_cov * h.transpose() * innov.inverse();
  const Mat<N, N> post = (Mat<N, N>::Identity() - k * h) * s.prior_cov;
  const Mat<N, N> next = f * post * f.transpose() + q;
  return (next - s.prior_cov).cwiseAbs().maxCoeff() / s.prior_cov.cwiseAbs().maxCoeff();
}

TEST(SteadyStateKalman, ScalarRandomWalkMatchesTheClosedForm) {
  // x+ = x + w (var q), z = x + v (var r): P^- = (q + sqrt(q^2 + 4 q r)) / 2, K = P / (P + r).
  for (double q : {1e-6, 1e-3, 1.0}) {
    for (double r : {1e-4, 1.0, 100.0}) {
      SteadyStateKalman<1, 1> s;
      ASSERT_EQ((DesignSteadyStateKalman<1, 1>(Mat<1, 1>::Identity(), Mat<1, 1>::Identity(), Mat<1, 1>::Constant(q),
                                               Mat<1, 1>::Constant(r), 64, 1e-14, &s)),
                Status::kOk);
      const double p = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
      EXPECT_NEAR(s.prior_cov(0, 0), p, 1e-10 * p) << q << " " << r;
      EXPECT_NEAR(s.gain(0, 0), p / (p + r), 1e-10) << q << " " << r;
    }
  }
}

TEST(SteadyStateKalman, DoublingEqualsThePlainRecursion) {
  // The CoM offset filter (3 states, 2 measurements, an unstable LIPM mode).
  ComOffsetEstimator com;
  const ComOffsetNoise noise{1e-3, 0.05, 5e-3, 2e-3, 0.02};
  ASSERT_EQ(com.Design(noise, 0.85, 9.81, 0.001), Status::kOk);
  const Mat3 f = ComOffsetEstimator::Transition(9.81 / 0.85, 0.001);
  Mat<2, 3> h;
  h << 1, 0, -1, 0, 1, 0;
  Mat3 q = Mat3::Zero();
  q.diagonal() << 1e-6 * 1e-3, 0.0025 * 1e-3, 25e-6 * 1e-3;
  Mat2 r = Mat2::Zero();
  r.diagonal() << 4e-6, 4e-4;
  SteadyStateKalman<3, 2> plain;
  ASSERT_EQ((IterateRiccati<3, 2>(f, h, q, r, 2000000, 1e-13, &plain)), Status::kOk);
  EXPECT_GT(plain.iterations, 1000);  // the plain recursion is slow ...
  EXPECT_LT(com.filter().iterations, 40);  // ... the doubling one is not
  EXPECT_LT((com.filter().gain - plain.gain).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((RiccatiResidual<3, 2>(f, h, q, r, com.filter())), 1e-10);
}

TEST(SteadyStateKalman, PelvisGainsAreStationaryAndStable) {
  PelvisKalmanFilter kf;
  const PelvisFilterNoise noise;
  ASSERT_EQ(kf.Design(noise, 0.001), Status::kOk);
  const auto f = PelvisKalmanFilter::Transition(0.001);
  const auto q = PelvisKalmanFilter::ProcessNoise(noise, 0.001);
  const auto h2 = PelvisKalmanFilter::DoubleSupportH();
  const auto h1 = PelvisKalmanFilter::SingleSupportH();
  EXPECT_LT((RiccatiResidual<9, 12>(f, h2, q, PelvisKalmanFilter::DoubleSupportR(noise), kf.double_support())), 1e-9);
  EXPECT_LT((RiccatiResidual<9, 6>(f, h1, q, PelvisKalmanFilter::SingleSupportR(noise), kf.single_support())), 1e-9);
  // The error dynamics e+ = (I - K H) F e are stable: spectral radius < 1.
  for (int support = 1; support <= 2; ++support) {
    Mat<9, 9> a;
    if (support == 2) a = (Mat<9, 9>::Identity() - kf.double_support().gain * h2) * f;
    else a = (Mat<9, 9>::Identity() - kf.single_support().gain * h1) * f;
    Eigen::EigenSolver<Eigen::MatrixXd> es(a);
    EXPECT_LT(es.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << support;
  }
  // Two feet measure the pelvis better than one: smaller position variance.
  EXPECT_LT(kf.double_support().posterior_cov(0, 0), kf.single_support().posterior_cov(0, 0));
  // A plain recursion over the first 20000 ticks approaches the same gain.
  SteadyStateKalman<9, 6> plain;
  EXPECT_EQ((IterateRiccati<9, 6>(f, h1, q, PelvisKalmanFilter::SingleSupportR(noise), 20000, 0.0, &plain)),
            Status::kIterationLimit);
  EXPECT_LT((plain.gain.topRows<6>() - kf.single_support().gain.topRows<6>()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(SteadyStateKalman, BadInputs) {
  SteadyStateKalman<1, 1> s;
  const Mat<1, 1> one = Mat<1, 1>::Identity();
  EXPECT_EQ((DesignSteadyStateKalman<1, 1>(one, one, one, Mat<1, 1>::Constant(std::nan("")), 64, 1e-12, &s)),
            Status::kInvalidInput);
  EXPECT_EQ((DesignSteadyStateKalman<1, 1>(one, one, one, Mat<1, 1>::Constant(-1.0), 64, 1e-12, &s)),
            Status::kNotPositiveDefinite);
  EXPECT_EQ((DesignSteadyStateKalman<1, 1>(one, one, one, one, 0, 1e-12, &s)), Status::kInvalidInput);
  // One doubling step cannot converge to 1e-16.
  EXPECT_EQ((DesignSteadyStateKalman<1, 1>(one, one, one, one, 1, 1e-16, &s)), Status::kIterationLimit);
  EXPECT_TRUE(s.gain.allFinite());
  PelvisKalmanFilter kf;
  PelvisFilterNoise bad;
  bad.foot_position_m = 0.0;
  EXPECT_EQ(kf.Design(bad, 0.001), Status::kInvalidInput);
  EXPECT_FALSE(kf.designed());
}

}  // namespace
}  // namespace fw::estimation
