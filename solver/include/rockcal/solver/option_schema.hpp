// One table per option struct of a scene: each field's section and SI name (the name validate()
// reports), its key and unit in scene files, and its allowed SI range. The scene reader and
// writer (cli/scene_file.cpp, calibrate/src/scene.cpp), the run key (canonical_inputs) and
// validate() all walk these tables, so a field cannot be missed in one of them. Checks between
// fields (an aspect ratio, the packing depth) stay in validate().
#pragma once

#include <cstdint>
#include <span>

#include "rockcal/solver/options.hpp"

namespace rockcal::solver {

template <typename Options>
struct OptionField {
  const char* section;  // "specimen"
  const char* name;     // the SI member as messages name it: "width" (specimen.width)
  const char* key;      // the scene-file key: "width_mm"
  double unit;          // SI value = file value x unit (1e-3 for mm)
  double lo, hi;        // allowed SI range
  bool open;            // (lo, hi) instead of [lo, hi]
  bool keyed;           // changes the numbers: part of the run key (threads is not)
  // Exactly one is set.
  double Options::*real = nullptr;
  int Options::*integer = nullptr;
  std::uint64_t Options::*count = nullptr;
  bool Options::*flag = nullptr;
  double value(const Options& o) const {
    return real      ? o.*real
           : integer ? double(o.*integer)
           : count   ? double(o.*count)
                     : double(o.*flag);
  }
};

std::span<const OptionField<SpecimenOptions>> specimen_fields();
std::span<const OptionField<FlatJointOptions>> flat_joint_fields();
std::span<const OptionField<LoadingOptions>> loading_fields();  // [test], besides its kind
std::span<const OptionField<RunControl>> run_fields();
std::span<const OptionField<SmoothJointOptions>> joint_fields();  // one [[joint]] table

// "section.name = value is outside the allowed range [lo, hi]" for the first field of `o` out
// of its range, or "".
template <typename Options>
std::string range_error(std::span<const OptionField<Options>> fields, const Options& o);

}  // namespace rockcal::solver
