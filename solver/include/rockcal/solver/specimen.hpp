// A bonded-particle specimen: the plain data produced by genesis and consumed by lab tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rockcal/solver/options.hpp"

namespace rockcal::solver {

// Disks of unit depth; particle_index is the position in these arrays.
struct ParticleSet {
  std::vector<double> x, y, radius;
  std::size_t size() const { return x.size(); }
};

// One flat joint per bonded grain pair (first_index < second_index), installed stress-free.
struct BondSet {
  std::vector<std::int32_t> first_index, second_index;
  std::size_t size() const { return first_index.size(); }
};

struct GenesisReport {
  std::size_t particle_count = 0;
  std::size_t floaters_removed = 0;
  std::size_t bond_count = 0;
  double porosity = 0.0;             // achieved 2D porosity (overlaps neglected)
  double coordination_number = 0.0;  // mean bonded contacts per particle
  double rmin = 0.0, rmax = 0.0;
  double packing_stress = 0.0;  // mean wall pressure before bonding [Pa]
  long steps = 0;
  double wall_seconds = 0.0;
};

struct Specimen {
  SpecimenOptions options;
  ParticleSet particles;
  BondSet bonds;
  GenesisReport report;
};

// Random packing inside frictionless walls, radius expansion, adjustment to the seating stress,
// floater removal and flat-joint installation (formulation note 6.2). Same options, same seed:
// the same specimen bit for bit. Throws std::invalid_argument on invalid options and
// std::runtime_error when packing fails.
Specimen generate_specimen(const SpecimenOptions& options, const FlatJointOptions& contacts,
                           const RunControl& control);

}  // namespace rockcal::solver
