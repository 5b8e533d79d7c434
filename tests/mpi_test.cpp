// Studies under mpirun on one machine (how CI runs it): rank 0 stores, the others compute, and the
// stored runs are the worker pool's, bit for bit.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "rockcal/db/run_store.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code = -1;
  std::string said;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Open MPI refuses root unless told; the sanitizer build's leak check would flag Open MPI's own
// allocations at exit, so it is off for the ranks.
Outcome run(const fs::path& dir, const std::string& cmd) {
  const std::string line = "cd " + dir.string() +
                           " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                           "ASAN_OPTIONS=detect_leaks=0 OMPI_MCA_rmaps_base_oversubscribe=1 "
                           "timeout 300 " +
                           cmd + " >said 2>&1";
  const int status = std::system(line.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "said")};
}

std::string mpirun(int ranks) {
  return std::string(MPIEXEC) + " -np " + std::to_string(ranks) + " " + ROCKCAL_EXE;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("rockcal_mpi_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The study's runs in both stores are the same runs: same keys, and for each the same status,
// message, inputs, steps, results and curves, to the bit.
void expect_same_study(const std::string& a_path, const std::string& b_path,
                       const std::string& study, std::size_t expected_runs) {
  rockcal::db::RunStore a(a_path), b(b_path);
  const auto a_id = a.find_study(study), b_id = b.find_study(study);
  ASSERT_TRUE(a_id && b_id) << study;
  auto a_keys = a.study_runs(*a_id), b_keys = b.study_runs(*b_id);
  std::sort(a_keys.begin(), a_keys.end());
  std::sort(b_keys.begin(), b_keys.end());
  EXPECT_EQ(a_keys.size(), expected_runs);
  ASSERT_EQ(a_keys, b_keys);
  for (const std::string& key : a_keys) {
    const auto x = a.find(key), y = b.find(key);
    ASSERT_TRUE(x && y) << key;
    EXPECT_EQ(x->status, y->status) << key;
    EXPECT_EQ(x->message, y->message) << key;
    EXPECT_EQ(x->inputs, y->inputs) << key;
    EXPECT_EQ(x->seed, y->seed) << key;
    EXPECT_EQ(x->steps, y->steps) << key;
    ASSERT_EQ(x->results.size(), y->results.size()) << key;
    for (const auto& [name, value] : x->results) {
      if (name == "genesis_seconds") continue;  // a wall time
      EXPECT_EQ(std::memcmp(&value, &y->results.at(name), sizeof value), 0)
          << key << " " << name << ": " << value << " vs " << y->results.at(name);
    }
    ASSERT_EQ(x->curves.size(), y->curves.size()) << key;
    for (std::size_t c = 0; c < x->curves.size(); ++c) {
      EXPECT_EQ(x->curves[c].columns, y->curves[c].columns) << key;
      EXPECT_EQ(x->curves[c].values, y->curves[c].values) << key;
    }
  }
}

}  // namespace

TEST(Mpi, TwoRanksStoreTheSameRunsAsTheWorkerPool) {
  const fs::path dir = fresh_dir("two");
  const std::string sweep = " sweep design --count 4 --wd 6 --no-progress";
  const Outcome pool =
      run(dir, std::string(ROCKCAL_EXE) + sweep + " --jobs 2 --db pool.db --out pool_out");
  ASSERT_EQ(pool.code, 0) << pool.said;
  const Outcome mpi = run(dir, mpirun(2) + sweep + " --db mpi.db --out mpi_out");
  ASSERT_EQ(mpi.code, 0) << mpi.said;
  // Distributed, not two copies of the worker pool racing on one file.
  EXPECT_NE(mpi.said.find("computed on 1 MPI worker rank, stored by rank 0"), std::string::npos)
      << mpi.said;
  expect_same_study((dir / "pool.db").string(), (dir / "mpi.db").string(),
                    "sweep/design/wd6/R1/n4/seed1", 8);
  // Rank 0 alone writes the tables: the same CSV of results as the worker pool's.
  EXPECT_EQ(slurp(dir / "pool_out" / "design_runs.csv"),
            slurp(dir / "mpi_out" / "design_runs.csv"));
  rockcal::db::RunStore mpi_store((dir / "mpi.db").string());
  EXPECT_EQ(mpi_store.run_count(), 8);  // no run stored twice
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Mpi, ThreeRanksResumeAStudyAndComputeOnlyWhatIsMissing) {
  // Half the study is stored by the worker pool; three ranks (two computing) finish it. The runs
  // already there are kept (same row, same time stamp), the rest match a worker-pool run.
  const fs::path dir = fresh_dir("resume");
  const std::string base = " sweep resolution --realisations 2 --no-progress";
  ASSERT_EQ(run(dir, std::string(ROCKCAL_EXE) + base + " --w-over-d 5,6 --db part.db --out a").code,
            0);
  std::map<std::string, std::string> before;
  {
    rockcal::db::RunStore part((dir / "part.db").string());
    ASSERT_EQ(part.run_count(), 8);
    const auto id = part.find_study("sweep/resolution/wd45/R2/wd5-6");
    ASSERT_TRUE(id);
    for (const auto& key : part.study_runs(*id)) before[key] = part.find(key)->created_at;
  }
  const Outcome mpi = run(dir, mpirun(3) + base + " --w-over-d 5,6,7 --db part.db --out b");
  ASSERT_EQ(mpi.code, 0) << mpi.said;
  EXPECT_NE(mpi.said.find("computed on 2 MPI worker ranks, stored by rank 0"), std::string::npos)
      << mpi.said;
  const Outcome pool =
      run(dir, std::string(ROCKCAL_EXE) + base + " --w-over-d 5,6,7 --db pool.db --out c");
  ASSERT_EQ(pool.code, 0) << pool.said;
  expect_same_study((dir / "pool.db").string(), (dir / "part.db").string(),
                    "sweep/resolution/wd45/R2/wd5-6-7", 12);
  rockcal::db::RunStore part((dir / "part.db").string());
  EXPECT_EQ(part.run_count(), 12);
  for (const auto& [key, created] : before)
    EXPECT_EQ(part.find(key)->created_at, created) << key << " was recomputed";
  if (!HasFailure()) fs::remove_all(dir);
}

// The calibration's report without what depends on the clock.
nlohmann::json without_times(nlohmann::json j) {
  j.erase("wall_seconds");
  j.erase("study");
  for (auto& h : j["history"]) {
    h.erase("cumulative_wall_seconds");
    h.erase("batch_wall_seconds");
  }
  return j;
}

TEST(Mpi, ACalibrationPoolsTheSameSpecimensUnderMpiAsOnTheWorkerPool) {
  // Tiny specimens and a run budget (not a time budget, which would differ between the two): the
  // loop's decisions (batches, corrections, estimates, status) are the same under two and three
  // ranks as on the worker pool, to the bit.
  const fs::path dir = fresh_dir("calibrate");
  {
    std::ofstream rock(dir / "tiny.toml");
    rock << "[rock]\nname = \"tiny\"\n[target]\nucs_MPa = 30.0\nts_MPa = 4.0\nE_GPa = 15.0\n"
            "nu = 0.22\n[structure]\nwidth_over_d = 6.0\n[calibration]\ntolerance = 0.2\n"
            "realisations = 2\nbudget_runs = 40\nbudget_minutes = 60.0\n";
  }
  const std::string cmd = " calibrate --rock tiny.toml --json --no-progress --threads 2";
  const Outcome pool = run(dir, std::string(ROCKCAL_EXE) + cmd + " --db pool.db --out pool_out");
  ASSERT_NE(pool.code, 3) << pool.said;
  const auto report = [&](const char* folder) {
    return nlohmann::json::parse(slurp(dir / folder / "calibration.json"));
  };
  const nlohmann::json expected = without_times(report("pool_out"));
  ASSERT_GE(expected["history"].size(), 2u) << pool.said;  // several batches were pooled
  for (int ranks : {2, 3}) {
    const std::string out = "mpi" + std::to_string(ranks);
    const Outcome mpi = run(dir, mpirun(ranks) + cmd + " --db " + out + ".db --out " + out);
    EXPECT_EQ(mpi.code, pool.code) << mpi.said;
    EXPECT_EQ(without_times(report(out.c_str())), expected) << ranks << " ranks";
    rockcal::db::RunStore store((dir / (out + ".db")).string());
    EXPECT_EQ(store.run_count(), expected["runs"].get<long>());  // every run stored once
  }
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Mpi, ARefusalOnRankZeroStopsEveryRankWithExitThree) {
  // The store is refused on rank 0 alone (only it opens the file): the waiting ranks must be let
  // go, not left hanging, and the reason printed once.
  const fs::path dir = fresh_dir("refused");
  fs::create_directories(dir / "a_folder");
  const Outcome o =
      run(dir, mpirun(2) + " sweep design --count 4 --wd 6 --no-progress --db a_folder --out o");
  EXPECT_EQ(o.code, 3) << o.said;
  const std::string reason = "it is a folder, not a run store file";
  const auto first = o.said.find(reason);
  EXPECT_NE(first, std::string::npos) << o.said;
  EXPECT_EQ(o.said.find(reason, first + 1), std::string::npos) << "printed more than once:\n"
                                                               << o.said;
  // Input every rank refuses alike, and commands that do not run distributed.
  const Outcome bad = run(dir, mpirun(2) + " sweep design --count 4 --wd 1 --out o");
  EXPECT_EQ(bad.code, 3) << bad.said;
  EXPECT_NE(bad.said.find("--wd"), std::string::npos) << bad.said;
  const Outcome other = run(dir, mpirun(2) + " run --out o");
  EXPECT_EQ(other.code, 3) << other.said;
  EXPECT_NE(other.said.find("only `rockcal sweep ...`, `rockcal study ...` and `rockcal calibrate "
                            "...` run under mpirun"),
            std::string::npos)
      << other.said;
  EXPECT_FALSE(fs::exists(dir / "o" / "design_runs.csv"));
  if (!HasFailure()) fs::remove_all(dir);
}
