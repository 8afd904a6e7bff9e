// elasticity.cc: Table 3.6 of the thesis as a joint-name lookup.
#include "firmware/joint/elasticity.h"

#include <string_view>

namespace fw::joint {

double ThesisLegCompliance_rad_per_Nm(const char* joint_name) {
  if (joint_name == nullptr) return 0.0;
  const std::string_view n(joint_name);
  if (n.find("_leg_") == std::string_view::npos) return 0.0;
  auto ends = [&](std::string_view s) { return n.size() >= s.size() && n.substr(n.size() - s.size()) == s; };
  if (ends("_hpz")) return 1.0 / 7000.0;
  if (ends("_hpx")) return 1.0 / 6000.0;
  if (ends("_hpy") || ends("_kny") || ends("_aky") || ends("_akx")) return 1e-4;
  return 0.0;
}

}  // namespace fw::joint
