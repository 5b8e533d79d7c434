// One scene's lab tests through the run store: the content key (every input that changes the
// numbers, at full precision, plus seed and code version), reuse of a stored run, or genesis +
// test + storage. Shared by `rockcal run` and `rockcal parity`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rockcal/db/run_store.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {

const char* kind_name(solver::LabTestKind kind);

struct LabRun {
  solver::LabTestKind kind;
  std::string key;
  db::RunRecord record;
  bool reused = false;  // found stored, not computed
  bool raced = false;   // computed, but another process stored the same run first
  std::optional<solver::LabResult> fresh;  // set when computed in this call
};

struct SceneRuns {
  std::vector<LabRun> runs;
  std::optional<solver::Specimen> specimen;  // generated only if some test was computed
};

// Runs each test of `kinds` on the scene's specimen (one specimen shared by all of them), or
// reuses the stored run. store may be null (always compute, nothing stored).
SceneRuns run_scene_tests(const Scene& scene, const std::vector<solver::LabTestKind>& kinds,
                          db::RunStore* store);

// Runs the UCS and direct-tension tests of every scene, independent runs in parallel on
// `workers` threads (each world on one thread), one store connection per worker (no store when
// store_path is empty). Each finished run is stored at once, so an interrupted batch loses only
// the runs in flight and a rerun skips what is stored. Prints a progress line (runs done, rate,
// time left) unless quiet.
std::vector<SceneRuns> run_batch(const std::vector<Scene>& scenes, const std::string& store_path,
                                 int workers, const std::string& label, bool quiet);

// A stored result, or nullopt when the run did not measure it.
std::optional<double> stored_value(const db::RunRecord& record, const char* name);

}  // namespace rockcal::cli
