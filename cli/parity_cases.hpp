// The published cases `rockcal parity` compares with: a TOML file of [[case]] tables, each
// naming a scene (relative to the file) with the published micro-parameters and the PFC2D values
// they gave ([case.pfc2d]: ucs_MPa, ts_MPa, E_GPa, nu).
#pragma once

#include <string>
#include <vector>

#include "scene_file.hpp"

namespace rockcal::cli {

// The four properties compared, with the stored result name and the reference key.
struct Property {
  const char* label;
  const char* result;     // in the run record
  const char* reference;  // in the case file's [case.pfc2d]
  bool from_ucs;
};
inline constexpr Property kProperties[] = {{"UCS [MPa]", "UCS_MPa", "ucs_MPa", true},
                                           {"TS [MPa]", "TS_MPa", "ts_MPa", false},
                                           {"E [GPa]", "E_GPa", "E_GPa", true},
                                           {"nu", "nu", "nu", true}};
inline constexpr int kPropertyCount = 4;

struct ParityCase {
  std::string name, source;
  Scene scene;
  double reference[kPropertyCount];
};

// Throws InputError naming the file and the case on any problem.
std::vector<ParityCase> read_parity_cases(const std::string& path);

}  // namespace rockcal::cli
