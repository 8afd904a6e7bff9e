// test_robots.h: the two robots the dynamics tests run on, and random states for them.
#pragma once

#include <cmath>
#include <random>

#include "firmware/core/types.h"
#include "firmware/model/configuration.h"
#include "firmware/model/dynamics.h"
#include "gen/test_models/atlas_v5_model.h"
#include "gen/test_models/h2_model.h"

// Compiled once, in test_robot_dynamics.cc (each test file would otherwise compile both).
extern template class fw::model::Dynamics<fw::robot::test_atlas_v5::Model>;
extern template class fw::model::Dynamics<fw::robot::test_h2::Model>;

namespace model_test {

// The project's robot and a second, independent one (Unitree H2, meshes stripped).
struct AtlasRobot {
  using Model = fw::robot::test_atlas_v5::Model;
  static constexpr const char* kUrdf = "firmware/robot/atlas_v5.urdf";
};
struct H2Robot {
  using Model = fw::robot::test_h2::Model;
  static constexpr const char* kUrdf = "tests/firmware/model/data/h2.urdf";
};

// Random states with a fixed seed: base position in [-1, 1]^3 m, uniformly random orientation,
// joints uniform within their limits ([-pi, pi] when unlimited), velocities in [-2, 2] and
// accelerations in [-5, 5] (SI units of each coordinate).
template <class Model>
class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : rng_(seed) {}

  fw::Vec<Model::kNq> Configuration() {
    fw::Vec<Model::kNq> q;
    for (int i = 0; i < 3; ++i) q(i) = Uniform(-1.0, 1.0);
    fw::Vec4 quat;
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < 4; ++i) quat(i) = n(rng_);
    quat.normalize();
    q.template segment<4>(3) = quat;
    for (int j = 0; j < Model::kNumJoints; ++j) {
      const auto& info = Model::kJoints[static_cast<std::size_t>(j)];
      const bool limited = std::isfinite(info.lower) && std::isfinite(info.upper);
      q(7 + j) = limited ? Uniform(info.lower, info.upper) : Uniform(-M_PI, M_PI);
    }
    return q;
  }
  fw::Vec<Model::kNv> Velocity() { return Vector(2.0); }
  fw::Vec<Model::kNv> Acceleration() { return Vector(5.0); }
  fw::Vec<Model::kNv> Vector(double bound) {
    fw::Vec<Model::kNv> v;
    for (int i = 0; i < Model::kNv; ++i) v(i) = Uniform(-bound, bound);
    return v;
  }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

 private:
  std::mt19937_64 rng_;
};

// max |a - b| / max |b| (max norms), the relative error the tests bound.
template <class A, class B>
double RelativeError(const A& a, const B& b) {
  const double scale = b.cwiseAbs().maxCoeff();
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return scale > 0.0 ? diff / scale : diff;
}

}  // namespace model_test
