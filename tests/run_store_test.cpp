// The SQLite run store: round trip, reuse by key, all-or-nothing writes, concurrency across
// threads and processes, and refusal of files that are not rockcal stores.
#include "rockcal/db/run_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#include "temporary_store.hpp"

namespace rockcal::db {
namespace {

using rockcal::testing::remove_store_files;

// Every store a test makes is removed when the test program ends, whatever the outcome, so
// repeated test runs leave nothing in the temporary directory.
std::vector<std::string>& made_stores() {
  static std::vector<std::string> paths;
  return paths;
}
struct RemoveMadeStores : ::testing::Environment {
  void TearDown() override {
    for (const std::string& path : made_stores()) remove_store_files(path);
  }
};
[[maybe_unused]] ::testing::Environment* const remove_made_stores =
    ::testing::AddGlobalTestEnvironment(new RemoveMadeStores);

std::string temp_db(const std::string& tag) {
  const std::string path =
      ::testing::TempDir() + "rockcal_" + tag + "_" + std::to_string(::getpid()) + ".db";
  remove_store_files(path);
  made_stores().push_back(path);
  return path;
}

// Built with snprintf: GCC 12 warns falsely (-Wrestrict) on chained std::string operator+.
std::string label(const char* prefix, int a, int b) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%d_%d", prefix, a, b);
  return buf;
}

RunRecord sample(const std::string& key) {
  RunRecord r;
  r.key = key;
  r.kind = "ucs";
  r.inputs = "[specimen]\nseed = 1\n";
  r.seed = 1;
  r.code_version = "test";
  r.host = "here";
  r.status = "completed";
  r.wall_seconds = 1.5;
  r.steps = 1234;
  r.results = {{"UCS_MPa", 50.2}, {"E_GPa", 11.0}, {"nu", 0.2}};
  r.curves = {{"stress_strain", {"strain", "stress"}, {0.0, 0.0, 0.001, 10.0, 0.002, 19.5}}};
  return r;
}

std::string sql_text(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
  std::string out;
  if (sqlite3_step(st) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST(RunStore, FreshFileGetsSchemaInWalMode) {
  const std::string path = temp_db("fresh");
  RunStore store(path);
  EXPECT_EQ(store.schema_version(), RunStore::kSchemaVersion);
  EXPECT_EQ(store.run_count(), 0);
  EXPECT_EQ(sql_text(path, "PRAGMA journal_mode"), "wal");
}

TEST(RunStore, RoundTripOfRunResultsAndCurves) {
  const std::string path = temp_db("roundtrip");
  RunStore store(path);
  const std::string key = run_key("inputs", 1, "v1");
  EXPECT_EQ(key.size(), 16u);
  EXPECT_NE(key, run_key("inputs", 2, "v1"));
  EXPECT_NE(key, run_key("inputs", 1, "v2"));
  ASSERT_TRUE(store.insert(sample(key)));
  EXPECT_FALSE(store.insert(sample(key)));  // kept, not overwritten
  const auto r = store.find(key);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->steps, 1234);
  EXPECT_DOUBLE_EQ(r->results.at("UCS_MPa"), 50.2);
  ASSERT_EQ(r->curves.size(), 1u);
  EXPECT_EQ(r->curves[0].columns, (std::vector<std::string>{"strain", "stress"}));
  EXPECT_EQ(r->curves[0].values, sample(key).curves[0].values);
  EXPECT_FALSE(r->created_at.empty());
}

TEST(RunStore, StoredRunIsReusedNotRecomputed) {
  const std::string path = temp_db("reuse");
  RunStore store(path);
  int computed = 0;
  auto compute = [&] {
    ++computed;
    return sample("");
  };
  bool reused = true;
  store.fetch_or_run("k1", compute, &reused);
  EXPECT_FALSE(reused);
  const RunRecord again = store.fetch_or_run("k1", compute, &reused);
  EXPECT_TRUE(reused);
  EXPECT_EQ(computed, 1);
  EXPECT_DOUBLE_EQ(again.results.at("nu"), 0.2);
  RunStore other(path);  // and across connections
  other.fetch_or_run("k1", compute, &reused);
  EXPECT_TRUE(reused);
  EXPECT_EQ(computed, 1);
}

TEST(RunStore, AWriterThatLosesTheRaceSaysSoAndIsNotReused) {
  // Two writers compute the same run; the second to commit finds the first's row. It computed,
  // so it is not "reused"; it raced, and it gets the stored run back.
  const std::string path = temp_db("race");
  RunStore first(path), second(path);
  bool reused = true, raced = true;
  auto compute_while_other_stores = [&] {
    bool r1 = false, r2 = false;
    first.fetch_or_run(
        "k1", [] { return sample(""); }, &r1, &r2);
    RunRecord mine = sample("");
    mine.results["nu"] = 0.3;  // distinguishable from the stored one
    return mine;
  };
  const RunRecord got = second.fetch_or_run("k1", compute_while_other_stores, &reused, &raced);
  EXPECT_FALSE(reused);
  EXPECT_TRUE(raced);
  EXPECT_DOUBLE_EQ(got.results.at("nu"), 0.2);  // the stored run, not the discarded one
  EXPECT_EQ(second.run_count(), 1);
  second.fetch_or_run(
      "k1", [] { return sample(""); }, &reused, &raced);
  EXPECT_TRUE(reused);
  EXPECT_FALSE(raced);
}

TEST(RunStore, FailedWriteLeavesNoPartialRows) {
  const std::string path = temp_db("partial");
  RunStore store(path);
  RunRecord bad = sample("broken");
  bad.curves[0].values.push_back(1.0);  // 7 values for 2 columns: fails after the runs row
  EXPECT_THROW(store.insert(bad), StoreError);
  EXPECT_FALSE(store.find("broken").has_value());
  EXPECT_EQ(store.run_count(), 0);
  EXPECT_EQ(sql_text(path, "SELECT count(*) FROM results"), "0");
}

TEST(RunStore, ConcurrentThreadsLoseNothing) {
  const std::string path = temp_db("threads");
  { RunStore init(path); }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      RunStore store(path);  // one connection per thread
      for (int i = 0; i < 25; ++i) store.insert(sample(label("t", t, i)));
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(RunStore(path).run_count(), 100);
}

TEST(RunStore, ConcurrentProcessesLoseNothing) {
  const std::string path = temp_db("processes");
  { RunStore init(path); }
  std::vector<pid_t> children;
  for (int p = 0; p < 3; ++p) {
    const pid_t pid = fork();
    if (pid == 0) {
      int rc = 0;
      try {
        RunStore store(path);
        for (int i = 0; i < 20; ++i) store.insert(sample(label("p", p, i)));
      } catch (...) {
        rc = 1;
      }
      _exit(rc);
    }
    children.push_back(pid);
  }
  {
    RunStore store(path);
    for (int i = 0; i < 20; ++i) store.insert(sample(label("parent", 0, i)));
  }
  for (pid_t c : children) {
    int status = 0;
    waitpid(c, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(RunStore(path).run_count(), 80);
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(RunStore, RefusesFilesThatAreNotRockcalStoresAndChangesNothing) {
  const std::string text = temp_db("text");
  std::ofstream(text) << "this is not a database, just a file someone pointed us at\n";
  const std::string before = bytes_of(text);
  try {
    RunStore s(text);
    FAIL() << "opened a text file";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a rockcal run store"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bytes_of(text), before);

  const std::string foreign = temp_db("foreign");
  sqlite3* db = nullptr;
  sqlite3_open(foreign.c_str(), &db);
  sqlite3_exec(db, "CREATE TABLE invoices (id INTEGER)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  const std::string foreign_before = bytes_of(foreign);
  EXPECT_THROW(RunStore s(foreign), StoreError);
  EXPECT_EQ(bytes_of(foreign), foreign_before);
}

TEST(RunStore, RefusesANewerSchema) {
  const std::string path = temp_db("newer");
  { RunStore s(path); }
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db, "PRAGMA user_version=99", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  try {
    RunStore s(path);
    FAIL() << "opened a newer schema";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sql_text(path, "PRAGMA user_version"), "99");
}

TEST(RunStore, StudiesRegressionsAndCalibrations) {
  const std::string path = temp_db("studies");
  RunStore store(path);
  store.insert(sample("a"));
  store.insert(sample("b"));
  const long id = store.create_study("wd-convergence", "{\"w/d\": [5, 10]}");
  EXPECT_EQ(store.create_study("wd-convergence", "{}"), id);  // resumable: same study
  store.add_to_study(id, "b");
  store.add_to_study(id, "a");
  store.add_to_study(id, "a");
  EXPECT_EQ(store.study_runs(id), (std::vector<std::string>{"a", "b"}));
  RegressionRecord reg{0,     "log_linear", "nu vs k*", {0.155, 0.053}, {0.002, 0.001},
                       0.995, 0.01,         40};
  store.save_regression(reg);
  const auto regs = store.regressions("log_linear");
  ASSERT_EQ(regs.size(), 1u);
  EXPECT_DOUBLE_EQ(regs[0].coefficients[0], 0.155);
  EXPECT_DOUBLE_EQ(regs[0].standard_errors[1], 0.001);
  EXPECT_GT(store.save_calibration({0, "{}", "{}", "{}", "[]"}), 0);
}

TEST(RunStore, NanStandardErrorsSurviveTheRoundTrip) {
  // An unidentifiable coefficient has a NaN standard error; reading it back must not truncate
  // the list there.
  const std::string path = temp_db("nan_se");
  RunStore store(path);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  RegressionRecord reg{0, "thesis_ucs", "d", {1.0, 2.0, 3.0}, {0.1, nan, 0.3}, 0.9, 0.05, 10};
  store.save_regression(reg);
  const auto regs = store.regressions("thesis_ucs");
  ASSERT_EQ(regs.size(), 1u);
  ASSERT_EQ(regs[0].standard_errors.size(), 3u);
  EXPECT_DOUBLE_EQ(regs[0].standard_errors[0], 0.1);
  EXPECT_TRUE(std::isnan(regs[0].standard_errors[1]));
  EXPECT_DOUBLE_EQ(regs[0].standard_errors[2], 0.3);
  EXPECT_EQ(regs[0].coefficients.size(), 3u);
}

}  // namespace
}  // namespace rockcal::db

namespace rockcal::db {
namespace {

TEST(RunStore, ReadOnlyFileIsRefusedAtOpenNamingTheFile) {
  if (geteuid() == 0) GTEST_SKIP() << "root can write a read-only file";
  const std::string path = temp_db("readonly");
  { RunStore s(path); }
  std::filesystem::permissions(path, std::filesystem::perms::owner_read);
  try {
    RunStore s(path);
    FAIL() << "opened a read-only store";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockcal::db

namespace rockcal::db {
namespace {

TEST(RunStore, StatusIsACodeWithTheReasonBesideItAndVersion1RowsAreSplit) {
  const std::string path = temp_db("status_code");
  {
    RunStore store(path);
    RunRecord r = sample("new");
    r.status = "no_elastic_regime";
    r.message = "only 3 curve points";
    store.insert(r);
    const auto back = store.find("new");
    ASSERT_TRUE(back);
    EXPECT_EQ(back->status, "no_elastic_regime");
    EXPECT_EQ(back->message, "only 3 curve points");
  }
  // A version-1 store kept "code: reason" in one column; opening it splits the old rows.
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_exec(db,
               "ALTER TABLE runs DROP COLUMN message;"
               "INSERT INTO runs (key, kind, inputs, seed, code_version, host, status, "
               "wall_seconds, steps, created_at) VALUES ('old', 'ucs', '', 1, 'v', 'h', "
               "'unstable: numerical instability: NaN', 1.0, 10, 'then');"
               "PRAGMA user_version = 1;",
               nullptr, nullptr, nullptr);
  sqlite3_close(db);
  RunStore store(path);
  EXPECT_EQ(store.schema_version(), 2);
  const auto old = store.find("old");
  ASSERT_TRUE(old);
  EXPECT_EQ(old->status, "unstable");
  EXPECT_EQ(old->message, "numerical instability: NaN");
  EXPECT_EQ(store.find("new")->status, "no_elastic_regime");
}

}  // namespace
}  // namespace rockcal::db

namespace rockcal::db {
namespace {

// A store of more than 50 pages, its WAL checkpointed into the file; returns its page count.
std::uintmax_t make_large_store(const std::string& path, int runs) {
  {
    RunStore store(path);
    for (int i = 0; i < runs; ++i) {
      RunRecord r = sample(label("big", i, 0));
      r.curves = {{"stress_strain", {"a", "b"}, std::vector<double>(2000, double(i))}};
      store.insert(r);
    }
  }
  return std::filesystem::file_size(path) / 4096;
}

void damage_pages(const std::string& path, std::uintmax_t first, std::uintmax_t every,
                  std::uintmax_t pages) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  for (std::uintmax_t page = first; page <= pages; page += every) {
    f.seekp(std::streamoff((page - 1) * 4096));
    f << std::string(16, '\xff');
  }
}

TEST(RunStore, DamagedInteriorPagesAreRefusedAtOpenAndNothingIsWritten) {
  // The header and schema still read; only the b-tree pages are broken. The open check finds it
  // before anything is written, names the file and how to recover it.
  for (const std::uintmax_t every : {5u, 0u}) {
    const std::string path = temp_db(every ? "damaged5" : "damaged1");
    const std::uintmax_t pages = make_large_store(path, 60);
    ASSERT_GT(pages, 50u);
    if (every)
      damage_pages(path, 5, every, pages);
    else
      damage_pages(path, 40, pages, pages);  // one page
    const std::string before = bytes_of(path);
    try {
      RunStore store(path);
      ADD_FAILURE() << "a damaged store was opened (every " << every << ")";
    } catch (const StoreDamagedError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find("damaged"), std::string::npos) << what;
      EXPECT_NE(what.find(".recover"), std::string::npos) << what;
    }
    EXPECT_EQ(bytes_of(path), before);
    EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  }
}

TEST(RunStore, DamageMetAfterOpenIsAStoreDamagedErrorNamingTheFile) {
  // Damage that appears while a store is open (another process, a failing disk) is met by a
  // statement, not by the open check: it must still be the damaged-store refusal (exit 3 with
  // the recovery advice), not a bare SQLite error. The store is larger than SQLite's page cache
  // (2 MB), so the reads after the damage go to the file.
  const std::string path = temp_db("damaged_late");
  const std::uintmax_t pages = make_large_store(path, 400);
  RunStore store(path);
  damage_pages(path, 5, 5, pages);
  try {
    for (int i = 0; i < 400; ++i) store.find(label("big", i, 0));
    ADD_FAILURE() << "every read of a store with damaged pages succeeded";
  } catch (const StoreDamagedError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(".recover"), std::string::npos) << e.what();
  }
}

// Runs body(p) in `count` forked processes that all start it at one instant (50 ms after the last
// fork); returns how many of them failed (threw, or did not exit 0).
int failures_in_processes(int count, const std::function<void(int)>& body) {
  const auto start = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  std::vector<pid_t> children;
  for (int p = 0; p < count; ++p) {
    const pid_t pid = fork();
    if (pid == 0) {
      while (std::chrono::steady_clock::now() < start) {
      }
      int rc = 0;
      try {
        body(p);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "process %d: %s\n", p, e.what());
        rc = 1;
      }
      _exit(rc);
    }
    children.push_back(pid);
  }
  int failed = 0;
  for (pid_t c : children) {
    int status = 0;
    waitpid(c, &status, 0);
    failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  return failed;
}

TEST(RunStore, NewStudiesOfOneNameAreDistinctEvenFromConcurrentProcesses) {
  const std::string path = temp_db("unique_studies");
  { RunStore init(path); }
  EXPECT_EQ(failures_in_processes(6,
                                  [&](int) {
                                    RunStore store(path);
                                    store.create_new_study("calibrate/r/2026-12-17T03:00:00Z",
                                                           "{}");
                                  }),
            0);
  RunStore store(path);
  std::set<long> ids;
  for (int n = 1; n <= 6; ++n) {
    const std::string name =
        "calibrate/r/2026-12-17T03:00:00Z" + (n == 1 ? std::string() : "#" + std::to_string(n));
    const auto id = store.find_study(name);
    ASSERT_TRUE(id.has_value()) << name;
    ids.insert(*id);
  }
  EXPECT_EQ(ids.size(), 6u);
  EXPECT_FALSE(store.find_study("calibrate/r/2026-12-17T03:00:00Z#7").has_value());
}

TEST(RunStore, ProcessesThatCreateOneNewStoreTogetherAllSucceed) {
  // The schema's creation and the switch to WAL meet in lock upgrades that SQLite answers with
  // an immediate SQLITE_BUSY: the open must wait and retry like every other write.
  for (int trial = 0; trial < 20; ++trial) {
    const std::string path = temp_db("fresh_race_" + std::to_string(trial));
    EXPECT_EQ(failures_in_processes(6,
                                    [&](int p) {
                                      RunStore store(path);
                                      store.insert(sample(label("race", trial, p)));
                                      store.create_study("sweep/x", "{}");
                                    }),
              0)
        << "trial " << trial;
    EXPECT_EQ(RunStore(path).run_count(), 6) << "trial " << trial;
  }
}

}  // namespace
}  // namespace rockcal::db
