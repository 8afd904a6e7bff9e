// replay_writer.cc: streaming JSON replay file of a simulation run (see replay_writer.h).
#include "sim_host/replay_writer.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace fw::sim {

namespace {

const char* ShapeTypeName(CollisionShape::Type t) {
  switch (t) {
    case CollisionShape::Type::kBox: return "box";
    case CollisionShape::Type::kSphere: return "sphere";
    case CollisionShape::Type::kCapsule: return "capsule";
    case CollisionShape::Type::kCylinder: return "cylinder";
  }
  return "?";
}

// Position and unit quaternion (w, x, y, z, w >= 0) of a pose.
void PoseValues(const Iso3& pose, double out[7]) {
  Quat q(pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  out[0] = pose.translation().x();
  out[1] = pose.translation().y();
  out[2] = pose.translation().z();
  out[3] = q.w();
  out[4] = q.x();
  out[5] = q.y();
  out[6] = q.z();
}

}  // namespace

ReplayWriter::~ReplayWriter() {
  std::string ignored;
  Close(&ignored);
}

void ReplayWriter::Number(double v, int decimals) {
  if (!std::isfinite(v)) {
    std::fputs("null", file_);
    return;
  }
  // Round first so that -0.00004 prints as 0, not -0.0000; trailing zeros are trimmed.
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0.0) r = 0.0;
  char buf[48];
  int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, r);
  if (std::strchr(buf, '.') != nullptr) {
    while (n > 0 && buf[n - 1] == '0') buf[--n] = '\0';
    if (n > 0 && buf[n - 1] == '.') buf[--n] = '\0';
  }
  std::fputs(buf, file_);
}

void ReplayWriter::Array(const double* v, int n, int decimals) {
  std::fputc('[', file_);
  for (int i = 0; i < n; ++i) {
    if (i > 0) std::fputc(',', file_);
    Number(v[i], decimals);
  }
  std::fputc(']', file_);
}

bool ReplayWriter::Open(const std::string& path, const LockstepRunner& runner, const SimOptions& options,
                        std::string* error) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    *error = "cannot write replay file " + path + ": " + std::strerror(errno);
    return false;
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  path_ = path;
  // The CSV log's row rule (LockstepRunner::Init).
  log_every_ = static_cast<int>(std::max<long long>(1, std::llround(options.rate_Hz / options.log_rate_Hz)));
  const RobotDescription& robot = runner.robot();
  const OdeWorld& world = runner.world();
  sole_link_[0] = robot.FindLink("l_sole");
  sole_link_[1] = robot.FindLink("r_sole");
  if (sole_link_[0] < 0 || sole_link_[1] < 0) {
    *error = "replay file: the robot has no l_sole / r_sole link";
    return false;
  }
  tick_s_ = 1.0 / options.rate_Hz;
  pushes_ = options.pushes;
  for (const PushSpec& p : pushes_) push_links_.push_back(robot.FindLink(p.body));  // Init checked them
  controller_world_offset_m_ =
      0.5 * (world.LinkPose(sole_link_[0]).translation().head<2>() + world.LinkPose(sole_link_[1]).translation().head<2>());

  std::fprintf(file_, "{\"format\":\"fw-replay\",\"version\":1,\"source\":\"sim\",\"scenario\":\"%s\",\"terrain_name\":\"%s\","
                      "\"duration_s\":%.6g,\"frame_dt_s\":%.9g,\n\"links\":[",
               options.scenario.c_str(), options.terrain.c_str(), runner.duration_s(),
               static_cast<double>(log_every_) / options.rate_Hz);
  double v[7];
  for (int l : robot.link_order()) {
    const LinkDesc& link = robot.links()[static_cast<std::size_t>(l)];
    if (link.shapes.empty()) continue;
    std::fprintf(file_, "%s\n{\"name\":\"%s\",\"shapes\":[", links_.empty() ? "" : ",", link.name.c_str());
    links_.push_back(l);
    for (std::size_t s = 0; s < link.shapes.size(); ++s) {
      const CollisionShape& shape = link.shapes[s];
      std::fprintf(file_, "%s{\"type\":\"%s\",", s > 0 ? "," : "", ShapeTypeName(shape.type));
      if (shape.type == CollisionShape::Type::kBox) {
        std::fputs("\"size\":", file_);
        Array(shape.box_size_m.data(), 3, 5);
      } else {
        std::fputs("\"radius\":", file_);
        Number(shape.radius_m, 5);
        std::fputs(",\"length\":", file_);
        Number(shape.length_m, 5);
      }
      PoseValues(shape.pose_in_link, v);
      std::fputs(",\"pos\":", file_);
      Array(v, 3, 5);
      std::fputs(",\"quat\":", file_);
      Array(v + 3, 4, 5);
      std::fputc('}', file_);
    }
    std::fputs("]}", file_);
  }
  std::fputs("],\n\"terrain\":[", file_);
  const std::vector<TerrainPiece> pieces = world.TerrainPieces();
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const TerrainPiece& p = pieces[i];
    if (i > 0) std::fputc(',', file_);
    if (p.plane) {
      std::fputs("{\"type\":\"plane\"}", file_);
      continue;
    }
    std::fputs("{\"type\":\"box\",\"size\":", file_);
    Array(p.box_size_m.data(), 3, 5);
    PoseValues(p.pose, v);
    std::fputs(",\"pos\":", file_);
    Array(v, 3, 4);
    std::fputs(",\"quat\":", file_);
    Array(v + 3, 4, 4);
    std::fprintf(file_, ",\"moving\":%s}", p.moving ? "true" : "false");
    if (p.moving) moving_pieces_.push_back(static_cast<int>(i));
  }
  std::fputs("],\n\"frames\":[", file_);
  Frame(runner);
  return true;
}

int ReplayWriter::PhaseIndex(const std::string& phase) {
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    if (phases_[i] == phase) return static_cast<int>(i);
  }
  phases_.push_back(phase);
  return static_cast<int>(phases_.size()) - 1;
}

void ReplayWriter::AfterTick(const LockstepRunner& runner) {
  if (file_ != nullptr && runner.stats().ticks % log_every_ == 0) Frame(runner);
}

void ReplayWriter::Frame(const LockstepRunner& runner) {
  const OdeWorld& world = runner.world();
  const controller::Controller& ctl = runner.controller();
  std::string phase = controller::ControllerModeName(ctl.mode());
  const WalkScenario* walk = runner.walk();
  if (walk != nullptr) {
    phase += std::string(" / ") + walking::WalkModeName(ctl.walking().mode()) + " / " +
             walking::GaitPhaseName(ctl.walking().phase());
  }
  if (runner.runtime().safety().tripped()) phase += " / safety damping";
  std::fprintf(file_, "%s\n{\"t\":", frames_ > 0 ? "," : "");
  Number(runner.time_s(), 4);
  std::fprintf(file_, ",\"phase\":%d,\"links\":[", PhaseIndex(phase));
  double v[7];
  for (std::size_t i = 0; i < links_.size(); ++i) {
    PoseValues(world.LinkPose(links_[i]), v);
    if (i > 0) std::fputc(',', file_);
    for (int k = 0; k < 7; ++k) {
      if (k > 0) std::fputc(',', file_);
      Number(v[k], 4);
    }
  }
  std::fputs("],\"com\":", file_);
  const Vec3 com = world.CenterOfMass();
  Array(com.data(), 3, 4);
  const double ground[3] = {com.x(), com.y(), world.TerrainHeight(com.x(), com.y())};
  std::fputs(",\"com_ground\":", file_);
  Array(ground, 3, 4);
  Vec2 cop;
  double fz_total = 0.0;
  std::fputs(",\"cop\":", file_);
  if (world.CenterOfPressure(&cop, &fz_total)) {
    const double c[3] = {cop.x(), cop.y(), world.TerrainHeight(cop.x(), cop.y())};
    Array(c, 3, 4);
  } else {
    std::fputs("null", file_);
  }
  // Per foot: the contact force on the foot's body and where it acts (the foot's centre of
  // pressure in the sole plane from the wrench about the world origin, tau = p x f).
  std::fputs(",\"forces\":[", file_);
  for (int foot = 0; foot < 2; ++foot) {
    const ContactWrench w = world.LinkContactWrench(sole_link_[foot]);
    const Vec3 sole = world.LinkPose(sole_link_[foot]).translation();
    Vec3 p = sole;
    const Vec3& f = w.force_world;
    if (f.z() > 1.0) {
      const double h = sole.z();
      p.x() = (h * f.x() - w.torque_world_origin.y()) / f.z();
      p.y() = (w.torque_world_origin.x() + h * f.y()) / f.z();
    }
    const double pf[6] = {p.x(), p.y(), p.z(), f.x(), f.y(), f.z()};
    if (foot > 0) std::fputc(',', file_);
    std::fputc('[', file_);
    for (int k = 0; k < 6; ++k) {
      if (k > 0) std::fputc(',', file_);
      Number(pf[k], k < 3 ? 4 : 1);
    }
    std::fputc(']', file_);
  }
  std::fputc(']', file_);
  if (walk != nullptr && ctl.walking().mode() != walking::WalkMode::kStanding) {
    // The footstep target, from the controller's world frame (origin between the soles at the
    // start, axes as the plant's) into the plant's.
    const walking::FootPose& s = ctl.walking().step_target();
    const double x = s.pos_m.x() + controller_world_offset_m_.x(), y = s.pos_m.y() + controller_world_offset_m_.y();
    const double step[4] = {x, y, world.TerrainHeight(x, y), s.yaw_rad};
    std::fputs(",\"step\":", file_);
    Array(step, 4, 4);
  }
  // --push forces acting in the tick that ended now (tested at its middle, as the runner does),
  // drawn at the pushed link's origin.
  bool first_push = true;
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    const PushSpec& p = pushes_[i];
    const double t_mid = runner.time_s() - 0.5 * tick_s_;
    if (push_links_[i] < 0 || t_mid < p.t_s || t_mid >= p.t_s + p.dur_s) continue;
    const Vec3 at = world.LinkPose(push_links_[i]).translation();
    const double pf[6] = {at.x(), at.y(), at.z(), p.force_N.x(), p.force_N.y(), p.force_N.z()};
    std::fputs(first_push ? ",\"pushes\":[" : ",", file_);
    first_push = false;
    Array(pf, 6, 4);
  }
  if (!first_push) std::fputc(']', file_);
  if (!moving_pieces_.empty()) {
    const std::vector<TerrainPiece> pieces = world.TerrainPieces();
    std::fputs(",\"blocks\":[", file_);
    for (std::size_t i = 0; i < moving_pieces_.size(); ++i) {
      PoseValues(pieces[static_cast<std::size_t>(moving_pieces_[i])].pose, v);
      if (i > 0) std::fputc(',', file_);
      for (int k = 0; k < 7; ++k) {
        if (k > 0) std::fputc(',', file_);
        Number(v[k], 4);
      }
    }
    std::fputc(']', file_);
  }
  std::fputc('}', file_);
  ++frames_;
}

bool ReplayWriter::Close(std::string* error) {
  if (file_ == nullptr) return true;
  std::fputs("],\n\"phases\":[", file_);
  for (std::size_t i = 0; i < phases_.size(); ++i) std::fprintf(file_, "%s\"%s\"", i > 0 ? "," : "", phases_[i].c_str());
  std::fputs("]}\n", file_);
  const bool failed = std::ferror(file_) != 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed || !closed) {
    *error = "writing the replay file " + path_ + " failed";
    return false;
  }
  return true;
}

}  // namespace fw::sim
