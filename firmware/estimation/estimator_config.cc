// estimator_config.cc: default estimator configuration for the robot this build is for.
#include "firmware/estimation/estimator_config.h"

#include "firmware/estimation/velocity_cutoffs.h"
#include "firmware/model/robot.h"

namespace fw::estimation {

Status MakeDefaultEstimatorConfig(EstimatorConfig* config) {
  *config = EstimatorConfig{};
  if (RobotModel::kNumJoints > static_cast<int>(hal::kMaxJoints)) return Status::kCapacityExceeded;
  for (int j = 0; j < RobotModel::kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    config->velocity_cutoff_Hz[i] = VelocityCutoffForJoint_Hz(RobotModel::kJoints[i].name);
  }
  return Status::kOk;
}

}  // namespace fw::estimation
