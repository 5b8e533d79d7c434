// Files people look at: the stress-strain curve as CSV and an SVG plot, the final specimen with
// its bonds and cracks as ParaView-readable legacy VTK.
#pragma once

#include <string>

#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"

namespace rockcal::solver {

void write_curve_csv(const LabResult& result, const std::string& path);
void write_curve_svg(const LabResult& result, const std::string& path);
// Particles (radius, rotation) as points; bonds as lines coloured by their intact fraction.
void write_specimen_vtk(const Specimen& specimen, const LabResult& result, const std::string& path);
// Crack events as line segments with mode (1 tension, 2 shear) and step.
void write_cracks_vtk(const LabResult& result, const std::string& path);

}  // namespace rockcal::solver
