// header_writer.h: GenModel -> the text of a compile-time robot model header (host tool).
#pragma once

#include <string>

#include "tools/model_gen/urdf_tree.h"

namespace model_gen {

struct HeaderOptions {
  std::string name_space;        // the model goes into fw::robot::<name_space>
  std::string source_label;      // file name shown in the header comment
  std::string source_hash;       // content hash of the URDF, shown in the header comment
  bool default_alias = false;    // also emit `namespace fw { using RobotModel = ...; }`
};

// The header text. Deterministic: the same model and options give the same bytes.
std::string WriteHeader(const GenModel& model, const HeaderOptions& options);

// A C++ identifier made from a robot name ("H2" -> "h2", "atlas-v5" -> "atlas_v5").
std::string NamespaceFor(const std::string& robot_name);

}  // namespace model_gen
