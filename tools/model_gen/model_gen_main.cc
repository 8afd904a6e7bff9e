// model_gen_main.cc: command line of the URDF -> compile-time C++ model generator (host tool).
//
//   model-gen --urdf ROBOT.urdf --out HEADER [--namespace NAME] [--default-alias]
// Writes HEADER only when its content changes (so dependants are not rebuilt needlessly).
// Exit status 0 on success, 1 on a rejected robot description, 2 on a usage or I/O error.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "tools/model_gen/header_writer.h"
#include "tools/model_gen/urdf_tree.h"

namespace {

int Usage() {
  std::cerr << "usage: model-gen --urdf ROBOT.urdf --out HEADER [--namespace NAME] [--default-alias]\n";
  return 2;
}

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
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--default-alias") {
      default_alias = true;
    } else if ((arg == "--urdf" || arg == "--out" || arg == "--namespace") && i + 1 < argc) {
      (arg == "--urdf" ? urdf_path : arg == "--out" ? out_path : name_space) = argv[++i];
    } else {
      return Usage();
    }
  }
  if (urdf_path.empty() || out_path.empty()) return Usage();

  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) {
    std::cerr << "model-gen: error: cannot read " << urdf_path << "\n";
    return 2;
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string xml = buffer.str();

  model_gen::GenModel model;
  try {
    model = model_gen::ReadUrdf(xml, urdf_path);
  } catch (const std::exception& e) {
    std::cerr << "model-gen: error: " << e.what() << "\n";
    return 1;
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
