#include "rockcal/calibrate/scene.hpp"

#include <charconv>
#include <ostream>
#include <span>
#include <sstream>

#include "rockcal/solver/option_schema.hpp"

namespace rockcal::calibrate {
namespace {
// A double as the shortest text that reads back to the same bits: a stored run's inputs file
// reproduces the run exactly (one ulp in a micro-parameter changes the failure path and the UCS
// by ~0.5 %, measured on Avro granite at w/d 45).
struct Exact {
  double value;
};
std::ostream& operator<<(std::ostream& o, Exact x) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x.value).ptr;
  return o.write(buf, end - buf);
}
}  // namespace

namespace {

// One [section] of the scene file from its option table, every value in the file's unit.
// An array of tables ([[joint]]) when `repeated`.
template <typename Options>
void write_section(std::ostream& o, std::span<const solver::OptionField<Options>> fields,
                   const Options& options, const std::string& first_line = "",
                   bool repeated = false) {
  const char* open = repeated ? "[[" : "[";
  const char* close = repeated ? "]]\n" : "]\n";
  o << open << fields.front().section << close << first_line;
  for (const auto& f : fields) {
    o << f.key << " = ";
    if (f.real)
      o << Exact{options.*f.real / f.unit};
    else if (f.integer)
      o << options.*f.integer;
    else if (f.count)
      o << options.*f.count;
    else
      o << (options.*f.flag ? "true" : "false");
    o << '\n';
  }
}

// The keyed fields of an option table in SI at full precision (17 digits), in table order.
template <typename Options>
void write_key(std::ostream& o, std::span<const solver::OptionField<Options>> fields,
               const Options& options) {
  for (const auto& f : fields)
    if (f.keyed) {
      if (f.count)
        o << ' ' << options.*f.count;  // a seed: every digit of the integer
      else
        o << ' ' << f.value(options);
    }
}

}  // namespace

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  write_section(o, solver::specimen_fields(), s.specimen);
  o << '\n';
  write_section(o, solver::flat_joint_fields(), s.flat_joint);
  o << '\n';
  write_section(o, solver::loading_fields(), s.loading,
                std::string("kind = \"") + solver::lab_test(s.loading.kind).name + "\"\n");
  o << '\n';
  write_section(o, solver::run_fields(), s.run);
  for (const solver::SmoothJointOptions& joint : s.joints) {
    o << '\n';
    write_section(o, solver::joint_fields(), joint, "", true);
  }
  return o.str();
}

std::string canonical_specimen(const solver::SpecimenOptions& sp) {
  // 17 significant digits round-trip every double: inputs that differ in any bit differ here.
  std::ostringstream o;
  o.precision(17);
  const auto& g = sp.genesis;
  o << "specimen";
  write_key(o, solver::specimen_fields(), sp);
  o << ' ' << solver::to_string(sp.shape) << "\ngenesis " << g.cloud_radius_fraction << ' '
    << g.expansion_stages << ' ' << g.stage_steps << ' ' << g.rearrangement_ratio << ' '
    << g.rearrangement_step_limit << ' ' << g.pressure_tolerance << ' ' << g.packing_ratio << ' '
    << g.servo_iteration_limit << ' ' << g.servo_steps << ' ' << g.servo_max_scale_step << ' '
    << g.local_damping << '\n';
  return o.str();
}

std::string genesis_inputs(const Scene& s) {
  std::ostringstream o;
  o.precision(17);
  o << canonical_specimen(s.specimen) << "genesis_run " << s.run.timestep_safety << '\n';
  return o.str();
}

std::string canonical_inputs(const Scene& s) {
  std::ostringstream o;
  o.precision(17);
  o << canonical_specimen(s.specimen) << "flat_joint";
  write_key(o, solver::flat_joint_fields(), s.flat_joint);
  o << "\ntest " << solver::lab_test(s.loading.kind).name;
  write_key(o, solver::loading_fields(), s.loading);
  o << "\nrun";
  write_key(o, solver::run_fields(), s.run);
  o << '\n';
  // Only a jointed scene has these lines, so every intact run keeps the key it had.
  for (const solver::SmoothJointOptions& joint : s.joints) {
    o << "joint";
    write_key(o, solver::joint_fields(), joint);
    o << '\n';
  }
  return o.str();
}

}  // namespace rockcal::calibrate
