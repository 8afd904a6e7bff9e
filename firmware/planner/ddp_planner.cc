// ddp_planner.cc: explicit instantiations of the DDP planner for the three CoM models.
#include "firmware/planner/ddp_planner.h"

namespace fw::planner {

template class DdpPlanner<PointMassModel>;
template class DdpPlanner<LipmModel>;
template class DdpPlanner<LipFlywheelModel>;

}  // namespace fw::planner
