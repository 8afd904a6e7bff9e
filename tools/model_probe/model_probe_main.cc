// model_probe_main.cc: JSON-lines probe of the build robot's dynamics, for checks from outside.
//
//   model-probe < states.jsonl > results.jsonl
// Input: one object per line, {"q": [nq numbers], "v": [nv], "a": [nv]} (blank lines skipped).
// Output: first a header object (sizes, joint and frame names, conventions), then one object per
// input line: "M" (nv x nv rows), "h", "tau" (RNEA of q, v, a), "com", "com_vel", "Jcom",
// "Jcom_dot_v", "C" (centroidal momentum matrix, 6 x nv rows), "Cdot_v", "momentum", "mass",
// "kinetic_energy", "potential_energy" and "frames": for every frame of the model (every URDF
// link: the moving links, then the named frames on fixed joints) {"pos": [3], "rot": [9
// row-major], "J": [6 rows of nv], "Jdot_v": [6]}. Conventions: the generated model header.
// Any bad line (bad JSON, missing or unknown key, wrong length, non-finite number, quaternion not
// of unit norm, or finite numbers so large that a result overflows to inf or NaN, which JSON
// cannot hold) is reported on stderr with its line number and ends the run with exit status 1.
// Exit status 2: a bad command line (the probe takes no arguments besides --help).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "firmware/model/robot.h"
#include "tools/cli/cli_options.h"
#include "tools/model_probe/json_value.h"

namespace {

using Dyn = fw::RobotDynamics;
using Model = fw::RobotModel;

class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A JSON number; a non-finite value has no JSON spelling ("nan", "inf" made the output invalid).
std::string Num(double x) {
  if (!std::isfinite(x)) throw BadInput("a result is not finite");
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

template <class Derived>
std::string Array(const Eigen::MatrixBase<Derived>& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? "," : "") + Num(v(i));
  return s + "]";
}

template <class Derived>
std::string Rows(const Eigen::MatrixBase<Derived>& m) {
  std::string s = "[";
  for (int r = 0; r < m.rows(); ++r) s += (r ? "," : "") + Array(m.row(r).transpose());
  return s + "]";
}

std::string Quoted(const char* name) { return std::string("\"") + name + "\""; }

template <int N>
fw::Vec<N> ReadVector(const model_probe::JsonValue& obj, const char* key) {
  const auto it = obj.members.find(key);
  if (it == obj.members.end()) throw BadInput(std::string("missing key \"") + key + "\"");
  const model_probe::JsonValue& arr = it->second;
  if (arr.kind != model_probe::JsonValue::Kind::kArray) throw BadInput(std::string("\"") + key + "\" is not an array");
  if (static_cast<int>(arr.items.size()) != N) {
    throw BadInput(std::string("\"") + key + "\" has " + std::to_string(arr.items.size()) + " numbers, expected " +
                   std::to_string(N));
  }
  fw::Vec<N> v;
  for (int i = 0; i < N; ++i) {
    const model_probe::JsonValue& x = arr.items[static_cast<std::size_t>(i)];
    if (x.kind != model_probe::JsonValue::Kind::kNumber) {
      throw BadInput(std::string("\"") + key + "\"[" + std::to_string(i) + "] is not a number");
    }
    if (!std::isfinite(x.number)) {
      throw BadInput(std::string("\"") + key + "\"[" + std::to_string(i) + "] is not finite");
    }
    v(i) = x.number;
  }
  return v;
}

std::string Header(const Dyn& dyn) {
  std::string s = "{\"robot\":" + Quoted(Model::kRobotName) + ",\"nq\":" + std::to_string(Model::kNq) +
                  ",\"nv\":" + std::to_string(Model::kNv) + ",\"joints\":[";
  for (int j = 0; j < Model::kNumJoints; ++j) s += (j ? "," : "") + Quoted(Model::kJoints[static_cast<std::size_t>(j)].name);
  s += "],\"frames\":[";
  for (int f = 0; f < Model::kNumFrames; ++f) s += (f ? "," : "") + Quoted(Model::kFrames[static_cast<std::size_t>(f)].name);
  s += std::string("],\"quat_order\":") + Quoted(Model::kQuatOrder) + ",\"base_velocity_frame\":{\"linear\":" +
       Quoted(Model::kBaseLinearVelocityFrame) + ",\"angular\":" + Quoted(Model::kBaseAngularVelocityFrame) +
       "},\"base_velocity_order\":" + Quoted(Model::kBaseVelocityOrder) +
       ",\"frame_jacobian\":\"rows [linear velocity of the frame origin; angular velocity], world axes\"" +
       ",\"cmm\":\"rows [linear momentum; angular momentum about the CoM], world axes\"" +
       ",\"gravity\":" + Array(dyn.gravity()) + "}";
  return s;
}

std::string Evaluate(Dyn& dyn, const std::string& line) {
  const model_probe::JsonValue obj = model_probe::ParseJson(line);
  if (obj.kind != model_probe::JsonValue::Kind::kObject) throw BadInput("a line must hold a JSON object");
  for (const auto& [key, value] : obj.members) {
    if (key != "q" && key != "v" && key != "a") throw BadInput("unknown key \"" + key + "\" (expected q, v, a)");
  }
  const auto q = ReadVector<Model::kNq>(obj, "q");
  const auto v = ReadVector<Model::kNv>(obj, "v");
  const auto a = ReadVector<Model::kNv>(obj, "a");
  const double qn = q.segment<4>(3).norm();
  if (std::fabs(qn - 1.0) > Dyn::kQuaternionNormTolerance) {
    throw BadInput("quaternion q[3:7] has norm " + Num(qn) + ", expected 1 (within 1e-3)");
  }
  Dyn::TangentVector tau;
  if (!fw::Ok(dyn.InverseDynamics(q, v, a, &tau))) throw BadInput("the dynamics rejected the state");
  dyn.ComputeMassMatrix();
  Dyn::ComJacobian jcom;
  dyn.CoMJacobian(&jcom);
  // Finite inputs can still overflow (v = 1e308 squares to inf): name the first such result.
  const struct {
    const char* name;
    bool finite;
  } results[] = {{"M", dyn.M().allFinite()},
                 {"h", dyn.h().allFinite()},
                 {"tau", tau.allFinite()},
                 {"com_vel", dyn.CoMVelocity().allFinite()},
                 {"Jcom_dot_v", dyn.CoMJdotV().allFinite()},
                 {"Cdot_v", dyn.CmmDotV().allFinite()},
                 {"momentum", dyn.CentroidalMomentum().allFinite()},
                 {"kinetic_energy", std::isfinite(dyn.KineticEnergy())},
                 {"potential_energy", std::isfinite(dyn.PotentialEnergy())}};
  for (const auto& r : results) {
    if (!r.finite) {
      throw BadInput(std::string("\"") + r.name +
                     "\" is not finite for this state (the inputs are finite but too large for double arithmetic)");
    }
  }
  std::string s = "{\"M\":" + Rows(dyn.M()) + ",\"h\":" + Array(dyn.h()) + ",\"tau\":" + Array(tau) +
                  ",\"com\":" + Array(dyn.CoM()) + ",\"com_vel\":" + Array(dyn.CoMVelocity()) +
                  ",\"Jcom\":" + Rows(jcom) + ",\"Jcom_dot_v\":" + Array(dyn.CoMJdotV()) +
                  ",\"C\":" + Rows(dyn.Cmm()) + ",\"Cdot_v\":" + Array(dyn.CmmDotV()) +
                  ",\"momentum\":" + Array(dyn.CentroidalMomentum()) + ",\"mass\":" + Num(Dyn::Mass()) +
                  ",\"kinetic_energy\":" + Num(dyn.KineticEnergy()) +
                  ",\"potential_energy\":" + Num(dyn.PotentialEnergy()) + ",\"frames\":{";
  static Dyn::Jacobian jac;
  for (int f = 0; f < Model::kNumFrames; ++f) {
    fw::Mat3 rot;
    fw::Vec3 pos;
    fw::Vec6 jdot_v;
    (void)dyn.FramePlacement(f, &rot, &pos);
    (void)dyn.FrameJacobian(f, &jac);
    (void)dyn.FrameJdotV(f, &jdot_v);
    const Eigen::Matrix<double, 9, 1> rot_row_major = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(rot).data());
    s += (f ? "," : "") + Quoted(Model::kFrames[static_cast<std::size_t>(f)].name) + ":{\"pos\":" + Array(pos) +
         ",\"rot\":" + Array(rot_row_major) + ",\"J\":" + Rows(jac) + ",\"Jdot_v\":" + Array(jdot_v) + "}";
  }
  return s + "}}";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"JSON-lines probe of the build robot's dynamics: reads {\"q\": [...], \"v\": [...], \"a\": [...]} lines "
               "on stdin, writes a header object and one result object per line on stdout.",
               "model-probe"};
  app.footer("Exit status: 0 every line evaluated, 1 a bad input line (named on stderr), 2 bad usage.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
  std::ios::sync_with_stdio(false);
  static Dyn dyn;
  std::cout << Header(dyn) << "\n";
  std::string line;
  long line_no = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      std::cout << Evaluate(dyn, line) << "\n";
    } catch (const std::exception& e) {
      std::cout.flush();
      std::cerr << "model-probe: error: input line " << line_no << ": " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}
