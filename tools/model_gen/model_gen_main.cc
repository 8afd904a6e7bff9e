// model_gen_main.cc: command line of the URDF -> compile-time C++ model generator (host tool).
//
//   model-gen --urdf ROBOT.urdf --out HEADER [--namespace NAME] [--default-alias]
// Writes HEADER only when its content changes (so dependants are not rebuilt needlessly).
// Exit status 0 on success, 1 on a rejected robot description (also: more joints than the
// firmware holds, names that cannot be written), 2 on a usage or I/O error (also: a directory,
// an empty or a binary file, a --namespace that is not a C++ identifier).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/cli/cli_options.h"
#include "tools/model_gen/header_writer.h"
#include "tools/model_gen/model_checks.h"
#include "tools/model_gen/urdf_tree.h"

namespace {

std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf_path, out_path, name_space;
  bool default_alias = false;
  CLI::App app{"Turns a floating-base URDF tree into the compile-time C++ robot model header of the firmware.",
               "model-gen"};
  app.add_option("--urdf", urdf_path, "robot description (URDF)")->required();
  app.add_option("--out", out_path, "header to write (only when its content changes)")->required();
  app.add_option("--namespace", name_space, "the model goes into fw::robot::NAME (default: from the robot name)");
  app.add_flag("--default-alias", default_alias, "also emit fw::RobotModel = this model");
  app.footer("Exit status: 0 written or unchanged, 1 a rejected robot description, 2 bad usage or files.");
  if (const int rc = tools_cli::Parse(app, argc, argv); rc >= 0) return rc;
  if (!name_space.empty()) {
    const std::string e = model_gen::CheckNamespace(name_space);
    if (!e.empty()) {
      std::cerr << "model-gen: error: " << e << "\n";
      return 2;
    }
  }

  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) {
    std::cerr << "model-gen: error: cannot read " << urdf_path << "\n";
    return 2;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string xml = buffer.str();
  if (const std::string e = model_gen::CheckInputFile(urdf_path, xml); !e.empty()) {
    std::cerr << "model-gen: error: " << e << "\n";
    return 2;
  }

  model_gen::GenModel model;
  try {
    model = model_gen::ReadUrdf(xml, urdf_path);
  } catch (const std::exception& e) {
    std::cerr << "model-gen: error: " << e.what() << "\n";
    return 1;
  }
  for (const std::string& e : {model_gen::CheckJointCapacity(model), model_gen::CheckNames(model)}) {
    if (!e.empty()) {
      std::cerr << "model-gen: error: " << urdf_path << ": " << e << "\n";
      return 1;
    }
  }
  for (const std::string& w : model.warnings) std::cerr << "model-gen: warning: " << urdf_path << ": " << w << "\n";

  model_gen::HeaderOptions opt;
  opt.name_space = name_space.empty() ? model_gen::NamespaceFor(model.robot_name) : name_space;
  opt.source_label = BaseName(urdf_path);
  opt.source_hash = Fnv1a64(xml);
  opt.default_alias = default_alias;
  const std::string text = model_gen::WriteHeader(model, opt);

  std::ifstream old(out_path, std::ios::binary);
  if (old) {
    std::stringstream existing;
    existing << old.rdbuf();
    if (existing.str() == text) return 0;
  }
  const std::string tmp = out_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) {
      std::cerr << "model-gen: error: cannot write " << tmp << "\n";
      return 2;
    }
  }
  if (std::rename(tmp.c_str(), out_path.c_str()) != 0) {
    std::cerr << "model-gen: error: cannot rename " << tmp << " to " << out_path << "\n";
    return 2;
  }
  return 0;
}
