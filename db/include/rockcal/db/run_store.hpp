// The run store: one SQLite file (WAL, busy timeout, foreign keys, versioned schema with
// migrations applied on open). Every run is stored whole or not at all under a content key, so a
// run already computed is reused, never recomputed. One RunStore per thread; many processes may
// share the file.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

struct sqlite3;

namespace rockcal::db {

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The file given as a store cannot be used as one (missing folder, a folder, not a store, damaged,
// read-only): a refusal of input, raised at open before any work.
struct StoreOpenError : StoreError {
  using StoreError::StoreError;
};
// The file is a store whose pages are damaged: found by the integrity check at open, or by SQLite
// (SQLITE_CORRUPT, SQLITE_NOTADB) at any later statement. The message names the file and how to
// recover its runs; whatever statement met the damage wrote nothing.
struct StoreDamagedError : StoreOpenError {
  using StoreOpenError::StoreOpenError;
};

// The advice given for a damaged store file (what = SQLite's own words).
std::string damaged_store_message(const std::string& path, const std::string& what);

struct Curve {
  std::string name;
  std::vector<std::string> columns;
  std::vector<double> values;  // row-major, columns.size() per row
};

struct RunRecord {
  std::string key;     // content hash of inputs + seed + code version
  std::string kind;    // ucs, tension, ...
  std::string inputs;  // canonical inputs (scene TOML)
  std::uint64_t seed = 0;
  std::string code_version;
  std::string host;
  std::string status;   // a code word: completed, strain_limit, unstable, no_elastic_regime, ...
  std::string message;  // the reason and remedy when not completed (empty otherwise)
  double wall_seconds = 0.0;
  long steps = 0;
  std::string created_at;                 // set by the store
  std::map<std::string, double> results;  // scalar outputs (UCS_MPa, E_GPa, ...)
  std::vector<Curve> curves;
};

struct RegressionRecord {
  long id = 0;
  std::string model, dataset;
  std::vector<double> coefficients, standard_errors;
  double r2 = 0.0, aarep = 0.0;
  int observations = 0;
};

struct CalibrationRecord {
  long id = 0;
  std::string target_json, proposal_json, verification_json, history_json;
};

// Content key: FNV-1a 64 of the parts, as 16 hex digits.
std::string run_key(const std::string& inputs, std::uint64_t seed, const std::string& code_version);

class RunStore {
 public:
  static constexpr int kSchemaVersion = 2;
  // $ROCKCAL_DB if set, else rockcal.db in the working directory.
  static std::string default_path();

  // Opens (creating if absent) and migrates. A file that is not a rockcal database, one with a
  // newer schema, or one that fails SQLite's quick_check (damaged pages) is refused with
  // StoreOpenError and left untouched.
  explicit RunStore(const std::string& path);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  const std::string& path() const { return path_; }
  int schema_version() const;
  long run_count() const;

  std::optional<RunRecord> find(const std::string& key) const;
  // Stores the run with its results and curves in one transaction; false if the key is already
  // stored (the stored run is kept). Throws StoreError (and stores nothing) on failure.
  bool insert(const RunRecord& run);
  // The stored run for key, or compute(), stored and returned. reused: the run was found stored
  // and not computed. raced: computed here, but another process stored the same key meanwhile;
  // the stored run (same inputs, seed and code, so the same numbers) is returned.
  RunRecord fetch_or_run(const std::string& key, const std::function<RunRecord()>& compute,
                         bool* reused = nullptr, bool* raced = nullptr);
  // The study's id, or nullopt when no study has that name (nothing is created).
  std::optional<long> find_study(const std::string& name) const;

  long create_study(const std::string& name, const std::string& spec);  // existing id if present
  // A study of its own: `name`, or `name#2`, `name#3`, ... when that is taken (one transaction,
  // so two processes never get the same one). Returns its id and name.
  std::pair<long, std::string> create_new_study(const std::string& name, const std::string& spec);
  void add_to_study(long study_id, const std::string& run_key);
  std::vector<std::string> study_runs(long study_id) const;

  long save_regression(const RegressionRecord& r);
  std::vector<RegressionRecord> regressions(const std::string& model = "") const;
  long save_calibration(const CalibrationRecord& c);

 private:
  void exec(const char* sql);
  void migrate();
  template <class F>
  auto transaction(F&& body) -> decltype(body());
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace rockcal::db
