// velocity_cutoffs.h: thesis Table 3.5, the cut-off frequency of each joint's velocity filter.
#pragma once

namespace fw::estimation {

// Cut-off (Hz) of the second-order Butterworth velocity filter for a joint, by the Atlas joint
// name (thesis Table 3.5): back z/y/x 10, neck 2, hip z 10, hip x 12.5, hip y / knee / ankle 15,
// shoulder z/x 7, elbow y/x 5, the three electric wrist joints 10. Joints the table does not
// name (other robots) get kDefaultVelocityCutoff_Hz. Matching is by name suffix, so both
// legs and both arms share one entry ("l_leg_hpx" and "r_leg_hpx" -> "_hpx").
inline constexpr double kDefaultVelocityCutoff_Hz = 10.0;
double VelocityCutoffForJoint_Hz(const char* joint_name);

}  // namespace fw::estimation
