// velocity_cutoffs.cc: Table 3.5 of the thesis as a name-suffix lookup.
#include "firmware/estimation/velocity_cutoffs.h"

#include <array>
#include <string_view>

namespace fw::estimation {
namespace {

struct CutoffEntry {
  std::string_view suffix;
  double cutoff_Hz;
};

// Thesis Table 3.5 (Hz), keyed by the Atlas v5 joint-name endings.
constexpr std::array<CutoffEntry, 16> kTable35 = {{
    {"back_bkz", 10.0}, {"back_bky", 10.0}, {"back_bkx", 10.0}, {"neck_ry", 2.0},
    {"_hpz", 10.0},     {"_hpx", 12.5},     {"_hpy", 15.0},     {"_kny", 15.0},
    {"_aky", 15.0},     {"_akx", 15.0},     {"_shz", 7.0},      {"_shx", 7.0},
    {"_ely", 5.0},      {"_elx", 5.0},      {"_wry", 10.0},     {"_wrx", 10.0},
}};

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

double VelocityCutoffForJoint_Hz(const char* joint_name) {
  if (joint_name == nullptr) return kDefaultVelocityCutoff_Hz;
  const std::string_view name(joint_name);
  for (const CutoffEntry& e : kTable35) {
    if (EndsWith(name, e.suffix)) return e.cutoff_Hz;
  }
  if (EndsWith(name, "_wry2")) return 10.0;  // third electric wrist joint (Table 3.5: 10 Hz)
  return kDefaultVelocityCutoff_Hz;
}

}  // namespace fw::estimation
