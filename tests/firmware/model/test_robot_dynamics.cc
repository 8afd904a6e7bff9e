// test_robot_dynamics.cc: the dynamics of the two test robots (test_robots.h), instantiated once.
#include "tests/firmware/model/test_robots.h"

template class fw::model::Dynamics<fw::robot::test_atlas_v5::Model>;
template class fw::model::Dynamics<fw::robot::test_h2::Model>;
