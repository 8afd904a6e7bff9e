// model_checks.h: what model-gen checks beyond the URDF's own rules: the input is a text file,
// the robot fits the firmware's fixed capacities, names can be written into C++ and into
// fw-robot's configuration, and --namespace is a C++ identifier. Each returns "" when fine,
// otherwise the message (the caller prefixes "model-gen: error: ").
#pragma once

#include <string>

#include "tools/model_gen/urdf_tree.h"

namespace model_gen {

// A directory, an empty file or one with NUL bytes is not a URDF (urdfdom says "document empty"
// for all three).
std::string CheckInputFile(const std::string& path, const std::string& bytes);

// At most hal::kMaxJoints moving joints (hal/robot_io_limits.h): sensor and command frames hold
// no more, and the firmware's fixed-size matrices are sized for that (a 199-joint tree failed to
// compile with Eigen's OBJECT_ALLOCATED_ON_STACK_IS_TOO_BIG; 42 joints overflowed CommandFrame).
std::string CheckJointCapacity(const GenModel& model);

// Joint names: no whitespace and no control characters (they are tokens of fw-robot's
// configuration lines and C++ string literals). Link, frame and capsule names and the robot
// name: no control characters. (UTF-8 is fine.)
std::string CheckNames(const GenModel& model);

// A C++ identifier ([A-Za-z_][A-Za-z0-9_]*), not a keyword, not reserved (no "__", no leading
// "_" + capital).
std::string CheckNamespace(const std::string& name);

}  // namespace model_gen
