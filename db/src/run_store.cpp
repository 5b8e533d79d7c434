#include "rockcal/db/run_store.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace rockcal::db {
namespace {

constexpr int kApplicationId = 0x524B434C;  // "RKCL"

// SQLITE_BUSY or SQLITE_LOCKED past the busy timeout, or at once where SQLite does not wait.
struct StoreBusyError : StoreError {
  using StoreError::StoreError;
};

// Schema migrations, applied in order; migration i brings user_version from i to i + 1.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE runs (
  key TEXT PRIMARY KEY,
  kind TEXT NOT NULL,
  inputs TEXT NOT NULL,
  seed INTEGER NOT NULL,
  code_version TEXT NOT NULL,
  host TEXT NOT NULL,
  status TEXT NOT NULL,
  wall_seconds REAL NOT NULL,
  steps INTEGER NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE results (
  run_key TEXT NOT NULL REFERENCES runs(key) ON DELETE CASCADE,
  name TEXT NOT NULL,
  value REAL,
  PRIMARY KEY (run_key, name)
);
CREATE TABLE curves (
  run_key TEXT NOT NULL REFERENCES runs(key) ON DELETE CASCADE,
  name TEXT NOT NULL,
  columns TEXT NOT NULL,
  data BLOB NOT NULL,
  PRIMARY KEY (run_key, name)
);
CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  spec TEXT NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE study_runs (
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  run_key TEXT NOT NULL REFERENCES runs(key),
  PRIMARY KEY (study_id, run_key)
);
CREATE TABLE regressions (
  id INTEGER PRIMARY KEY,
  model TEXT NOT NULL,
  dataset TEXT NOT NULL,
  coefficients TEXT NOT NULL,
  standard_errors TEXT NOT NULL,
  r2 REAL NOT NULL,
  aarep REAL NOT NULL,
  observations INTEGER NOT NULL,
  created_at TEXT NOT NULL
);
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  target TEXT NOT NULL,
  proposal TEXT NOT NULL,
  verification TEXT NOT NULL,
  history TEXT NOT NULL,
  created_at TEXT NOT NULL
);
)sql",
    // 2: the status is a code word (completed, unstable, no_elastic_regime, ...) and its reason a
    // separate column, so nothing parses free text back; old "code: reason" rows are split.
    R"sql(
ALTER TABLE runs ADD COLUMN message TEXT NOT NULL DEFAULT '';
UPDATE runs SET message = substr(status, instr(status, ': ') + 2),
                status = substr(status, 1, instr(status, ': ') - 1)
  WHERE instr(status, ': ') > 0;
)sql",
};
constexpr int kMigrationCount = sizeof(kMigrations) / sizeof(kMigrations[0]);
static_assert(kMigrationCount == RunStore::kSchemaVersion);

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string join(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(17);
  s << '[';
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  s << ']';
  return s.str();
}

// Inverse of join. strtod, unlike operator>>, reads "nan" and "inf", so a NaN standard error
// (an unidentifiable coefficient) survives the round trip instead of truncating the list.
std::vector<double> split(const std::string& text) {
  std::vector<double> v;
  std::string t = text;
  for (char& c : t)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  const char* p = t.c_str();
  while (true) {
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    if (end == p) break;
    v.push_back(x);
    p = end;
  }
  return v;
}

// A failed SQLite call as an exception: damage (a malformed page, a page that is not a database
// page) is StoreDamagedError naming the file, so every command refuses it with exit 3 and the
// recovery advice instead of a bare "SQLite step failed".
[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what) {
  const int primary = rc & 0xff;
  const std::string msg = sqlite3_errmsg(db);
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
    const char* file = sqlite3_db_filename(db, "main");
    throw StoreDamagedError(damaged_store_message(file && *file ? file : "the run store", msg));
  }
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED) throw StoreBusyError(what + ": " + msg);
  throw StoreError(what + ": " + msg);
}

// A prepared statement with bound parameters, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (const int rc = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); rc != SQLITE_OK)
      fail(db, rc, "SQLite prepare failed");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(stmt_, i, v.c_str(), int(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Statement& bind(int i, double v) {
    check(sqlite3_bind_double(stmt_, i, v));
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(stmt_, i, v));
    return *this;
  }
  Statement& bind_blob(int i, const void* data, int bytes) {
    check(sqlite3_bind_blob(stmt_, i, data, bytes, SQLITE_TRANSIENT));
    return *this;
  }
  bool step() {  // true while a row is available
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, rc, "SQLite step failed");
  }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(stmt_, c);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  std::vector<double> doubles(int c) const {
    const int bytes = sqlite3_column_bytes(stmt_, c);
    std::vector<double> v(std::size_t(bytes) / sizeof(double));
    if (bytes) std::memcpy(v.data(), sqlite3_column_blob(stmt_, c), v.size() * sizeof(double));
    return v;
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, rc, "SQLite bind failed");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

std::string run_key(const std::string& inputs, std::uint64_t seed, const std::string& version) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // separator
  };
  mix(inputs);
  mix(std::to_string(seed));
  mix(version);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string damaged_store_message(const std::string& path, const std::string& what) {
  // quick_check answers in lines ("*** in database main ***", "Page 10: ..."): keep one line.
  std::string said;
  std::istringstream lines(what);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line.rfind("***", 0) != 0) said += (said.empty() ? "" : "; ") + line;
  return path + " is a SQLite database that cannot be read (" + (said.empty() ? what : said) +
         "): the file is damaged or truncated, and nothing more was written to it. If it holds "
         "runs, recover them into a new store with `sqlite3 " +
         path + " .recover | sqlite3 recovered.db` and pass --db recovered.db";
}

std::string RunStore::default_path() {
  const char* env = std::getenv("ROCKCAL_DB");
  return env && *env ? env : "rockcal.db";
}

namespace {

// Why a store file cannot be opened, in the file system's terms, before SQLite's generic
// "unable to open database file"; empty when nothing is wrong that can be seen from outside.
std::string unopenable_reason(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return "the path is empty (give a file name, or --no-db to store nothing)";
  std::error_code ec;
  const fs::path p(path);
  const auto link = fs::symlink_status(p, ec);
  if (fs::is_symlink(link)) {
    std::error_code follow;
    const auto target = fs::status(p, follow);
    if (follow && follow != std::errc::no_such_file_or_directory)
      return "it is a symbolic link that cannot be followed (" + follow.message() + ")";
    if (!fs::exists(target))
      return "it is a symbolic link to " + fs::read_symlink(p, ec).string() +
             ", which does not exist";
  }
  const fs::path absolute = fs::absolute(p, ec);
  for (const char* kernel : {"/proc", "/sys", "/dev"})
    if (absolute.string().rfind(std::string(kernel) + "/", 0) == 0)
      return std::string("it is in the kernel's ") + kernel +
             " file system, where no run store can live";
  const auto st = fs::status(p, ec);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (fs::exists(st)) {
    if (fs::is_directory(st)) return "it is a folder, not a run store file";
    if (!fs::is_regular_file(st)) return "it is not a regular file";
    if (::access(path.c_str(), R_OK) != 0) return "the file is not readable (permissions)";
    // WAL mode keeps two files beside the store (-wal, -shm) that every connection may create.
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      return "its folder " + dir.string() +
             " is not writable, and a run store (SQLite in WAL mode) creates its -wal and -shm "
             "files beside it; the file itself is fine: copy it to a writable folder";
    return {};
  }
  if (!fs::is_directory(dir, ec))
    return "the folder " + dir.string() + " does not exist, so the store cannot be created there";
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    return "the folder " + dir.string() + " is not writable, so the store cannot be created there";
  return {};
}

// The files this process has checked (quick_check) since it started, by absolute path.
std::mutex checked_mutex;
std::set<std::string>& checked_files() {
  static std::set<std::string> files;
  return files;
}
std::string file_identity(const std::string& path) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : canonical.string();
}
bool first_open_in_process(const std::string& path) {
  std::lock_guard lock(checked_mutex);
  return checked_files().insert(file_identity(path)).second;
}
void forget_open(const std::string& path) {
  std::lock_guard lock(checked_mutex);
  checked_files().erase(file_identity(path));
}

// The first bytes of every SQLite 3 database file.
bool has_sqlite_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char head[16] = {};
  f.read(head, sizeof head);
  if (f.gcount() == 0) return true;  // empty: SQLite makes it a new database
  return f.gcount() == 16 && std::memcmp(head, "SQLite format 3", 16) == 0;
}

}  // namespace

RunStore::RunStore(const std::string& path) : path_(path) {
  if (const std::string why = unopenable_reason(path); !why.empty())
    throw StoreOpenError(path + ": cannot open the run store: " + why + "; nothing was run");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw StoreOpenError(path + ": cannot open the run store: " + msg);
  }
  sqlite3_busy_timeout(db_, 30000);
  // SQLite opens a file it may not write read-only without complaint and fails only at the first
  // write, after the work is done: refuse it here, naming the file, before anything runs.
  if (sqlite3_db_readonly(db_, "main") == 1) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreOpenError(path +
                         ": the run store is read-only (check the file's permissions, or pass "
                         "another --db); nothing was run");
  }
  // Two processes that create one new store together can meet in a lock upgrade that SQLite
  // answers with SQLITE_BUSY at once, without the busy timeout (a shared lock waiting for an
  // exclusive one, e.g. the switch to WAL): setting the store up retries for as long as any other
  // write would wait.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  for (int attempt = 0;; ++attempt) {
    try {
      migrate();
      break;
    } catch (const StoreBusyError&) {
      if (std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5 + 7 * (attempt % 8)));
        continue;
      }
      sqlite3_close(db_);
      db_ = nullptr;
      throw StoreOpenError(path +
                           ": the run store stayed locked by another process for 30 s "
                           "while it was being set up; nothing was run");
    } catch (...) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
  }
}

RunStore::~RunStore() { sqlite3_close(db_); }

void RunStore::exec(const char* sql) {
  char* err = nullptr;
  if (const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, &err); rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    const int primary = rc & 0xff;
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
      throw StoreDamagedError(damaged_store_message(path_, msg));
    if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED)
      throw StoreBusyError(path_ + ": " + msg);
    throw StoreError(path_ + ": " + msg);
  }
}

template <class F>
auto RunStore::transaction(F&& body) -> decltype(body()) {
  // IMMEDIATE takes the write lock up front, so concurrent writers queue on the busy timeout
  // instead of failing at commit.
  exec("BEGIN IMMEDIATE");
  try {
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      exec("COMMIT");
    } else {
      auto r = body();
      exec("COMMIT");
      return r;
    }
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void RunStore::migrate() {
  // Identify the file before changing anything: reading the header fails on a non-database.
  int app = 0, version = 0, tables = 0;
  try {
    Statement a(db_, "PRAGMA application_id");
    if (a.step()) app = int(a.integer(0));
    Statement v(db_, "PRAGMA user_version");
    if (v.step()) version = int(v.integer(0));
    Statement t(db_, "SELECT count(*) FROM sqlite_master");
    if (t.step()) tables = int(t.integer(0));
  } catch (const StoreError& e) {
    if (dynamic_cast<const StoreBusyError*>(&e)) throw;  // the constructor waits and retries
    // Tell a foreign file from a damaged store: the advice differs, and neither is "delete it".
    if (!has_sqlite_header(path_))
      throw StoreOpenError(
          path_ +
          " is not a SQLite database (it lacks the SQLite header), so not a rockcal "
          "run store; it was not changed. Pass another --db");
    if (dynamic_cast<const StoreDamagedError*>(&e)) throw;
    throw StoreOpenError(path_ + ": cannot open the run store (" + e.what() +
                         "); it was not changed");
  }
  const bool fresh = app == 0 && version == 0 && tables == 0;
  if (!fresh && app != kApplicationId)
    throw StoreOpenError(path_ +
                         " is a SQLite database but not a rockcal run store (application_id " +
                         std::to_string(app) + "); nothing was changed");
  if (version > kSchemaVersion)
    throw StoreOpenError(path_ + " has schema version " + std::to_string(version) +
                         ", newer than this rockcal (" + std::to_string(kSchemaVersion) +
                         "); upgrade rockcal. Nothing was changed");
  // Damaged interior pages pass the header reads above and break a statement later, possibly
  // after a study row went in: check every page's structure before anything is written.
  // quick_check skips the index-content comparison of integrity_check (docs/store.md: its cost).
  // Once per process and file: a batch opens one connection per worker, and the check costs
  // about 0.8 ms per MB (docs/store.md).
  if (!fresh && first_open_in_process(path_)) {
    Statement q(db_, "PRAGMA quick_check(1)");
    const std::string verdict = q.step() ? q.text(0) : "no answer";
    if (verdict != "ok") {
      forget_open(path_);
      throw StoreDamagedError(damaged_store_message(path_, verdict));
    }
  }
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA foreign_keys=ON");
  exec("PRAGMA synchronous=NORMAL");
  if (version == kSchemaVersion) return;
  transaction([&] {
    // Re-read inside the write lock: another process may have migrated meanwhile.
    Statement v(db_, "PRAGMA user_version");
    int current = v.step() ? int(v.integer(0)) : 0;
    for (; current < kSchemaVersion; ++current) exec(kMigrations[current]);
    exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
    exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
  });
}

int RunStore::schema_version() const {
  Statement v(db_, "PRAGMA user_version");
  return v.step() ? int(v.integer(0)) : 0;
}

long RunStore::run_count() const {
  Statement s(db_, "SELECT count(*) FROM runs");
  return s.step() ? long(s.integer(0)) : 0;
}

std::optional<RunRecord> RunStore::find(const std::string& key) const {
  Statement s(db_,
              "SELECT kind, inputs, seed, code_version, host, status, wall_seconds, steps, "
              "created_at, message FROM runs WHERE key = ?1");
  s.bind(1, key);
  if (!s.step()) return std::nullopt;
  RunRecord r;
  r.key = key;
  r.kind = s.text(0);
  r.inputs = s.text(1);
  r.seed = std::uint64_t(s.integer(2));
  r.code_version = s.text(3);
  r.host = s.text(4);
  r.status = s.text(5);
  r.wall_seconds = s.real(6);
  r.steps = long(s.integer(7));
  r.created_at = s.text(8);
  r.message = s.text(9);
  Statement res(db_, "SELECT name, value FROM results WHERE run_key = ?1 ORDER BY name");
  res.bind(1, key);
  while (res.step()) r.results[res.text(0)] = res.real(1);
  Statement cur(db_, "SELECT name, columns, data FROM curves WHERE run_key = ?1 ORDER BY name");
  cur.bind(1, key);
  while (cur.step()) {
    Curve c;
    c.name = cur.text(0);
    std::istringstream cols(cur.text(1));
    for (std::string col; std::getline(cols, col, ',');) c.columns.push_back(col);
    c.values = cur.doubles(2);
    r.curves.push_back(std::move(c));
  }
  return r;
}

bool RunStore::insert(const RunRecord& run) {
  if (run.key.empty()) throw StoreError("run without a key");
  return transaction([&] {
    Statement exists(db_, "SELECT 1 FROM runs WHERE key = ?1");
    exists.bind(1, run.key);
    if (exists.step()) return false;
    Statement s(
        db_,
        "INSERT INTO runs (key, kind, inputs, seed, code_version, host, status, "
        "wall_seconds, steps, created_at, message) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, "
        "?10, ?11)");
    s.bind(1, run.key).bind(2, run.kind).bind(3, run.inputs).bind(4, std::int64_t(run.seed));
    s.bind(5, run.code_version).bind(6, run.host).bind(7, run.status).bind(8, run.wall_seconds);
    s.bind(9, std::int64_t(run.steps)).bind(10, now_utc()).bind(11, run.message);
    s.step();
    for (const auto& [name, value] : run.results) {
      Statement r(db_, "INSERT INTO results (run_key, name, value) VALUES (?1, ?2, ?3)");
      r.bind(1, run.key).bind(2, name).bind(3, value);
      r.step();
    }
    for (const Curve& c : run.curves) {
      if (!c.columns.empty() && c.values.size() % c.columns.size() != 0)
        throw StoreError("curve " + c.name + ": values do not fill whole rows");
      std::string cols;
      for (const auto& col : c.columns) cols += (cols.empty() ? "" : ",") + col;
      Statement r(db_, "INSERT INTO curves (run_key, name, columns, data) VALUES (?1, ?2, ?3, ?4)");
      r.bind(1, run.key).bind(2, c.name).bind(3, cols);
      r.bind_blob(4, c.values.data(), int(c.values.size() * sizeof(double)));
      r.step();
    }
    return true;
  });
}

RunRecord RunStore::fetch_or_run(const std::string& key, const std::function<RunRecord()>& compute,
                                 bool* reused, bool* raced) {
  if (raced) *raced = false;
  if (auto stored = find(key)) {
    if (reused) *reused = true;
    return *stored;
  }
  if (reused) *reused = false;
  RunRecord r = compute();
  r.key = key;
  if (r.host.empty()) {
    char host[256] = "unknown";
    gethostname(host, sizeof host);
    r.host = host;
  }
  const bool inserted = insert(r);
  if (raced) *raced = !inserted;
  return *find(key);  // if another process stored it first, theirs is the run
}

std::optional<long> RunStore::find_study(const std::string& name) const {
  Statement f(db_, "SELECT id FROM studies WHERE name = ?1");
  f.bind(1, name);
  if (f.step()) return long(f.integer(0));
  return std::nullopt;
}

long RunStore::create_study(const std::string& name, const std::string& spec) {
  return transaction([&] {
    Statement f(db_, "SELECT id FROM studies WHERE name = ?1");
    f.bind(1, name);
    if (f.step()) return long(f.integer(0));
    Statement s(db_, "INSERT INTO studies (name, spec, created_at) VALUES (?1, ?2, ?3)");
    s.bind(1, name).bind(2, spec).bind(3, now_utc());
    s.step();
    return long(sqlite3_last_insert_rowid(db_));
  });
}

std::pair<long, std::string> RunStore::create_new_study(const std::string& name,
                                                        const std::string& spec) {
  return transaction([&] {
    for (int n = 1;; ++n) {
      const std::string candidate = n == 1 ? name : name + "#" + std::to_string(n);
      Statement f(db_, "SELECT 1 FROM studies WHERE name = ?1");
      f.bind(1, candidate);
      if (f.step()) continue;
      Statement s(db_, "INSERT INTO studies (name, spec, created_at) VALUES (?1, ?2, ?3)");
      s.bind(1, candidate).bind(2, spec).bind(3, now_utc());
      s.step();
      return std::make_pair(long(sqlite3_last_insert_rowid(db_)), candidate);
    }
  });
}

void RunStore::add_to_study(long study_id, const std::string& key) {
  transaction([&] {
    Statement s(db_, "INSERT OR IGNORE INTO study_runs (study_id, run_key) VALUES (?1, ?2)");
    s.bind(1, std::int64_t(study_id)).bind(2, key);
    s.step();
  });
}

std::vector<std::string> RunStore::study_runs(long study_id) const {
  Statement s(db_, "SELECT run_key FROM study_runs WHERE study_id = ?1 ORDER BY run_key");
  s.bind(1, std::int64_t(study_id));
  std::vector<std::string> keys;
  while (s.step()) keys.push_back(s.text(0));
  return keys;
}

long RunStore::save_regression(const RegressionRecord& r) {
  return transaction([&] {
    Statement s(
        db_,
        "INSERT INTO regressions (model, dataset, coefficients, standard_errors, r2, aarep, "
        "observations, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    s.bind(1, r.model).bind(2, r.dataset).bind(3, join(r.coefficients));
    s.bind(4, join(r.standard_errors)).bind(5, r.r2).bind(6, r.aarep);
    s.bind(7, std::int64_t(r.observations)).bind(8, now_utc());
    s.step();
    return long(sqlite3_last_insert_rowid(db_));
  });
}

std::vector<RegressionRecord> RunStore::regressions(const std::string& model) const {
  Statement s(db_,
              "SELECT id, model, dataset, coefficients, standard_errors, r2, aarep, observations "
              "FROM regressions WHERE ?1 = '' OR model = ?1 ORDER BY id");
  s.bind(1, model);
  std::vector<RegressionRecord> out;
  while (s.step()) {
    RegressionRecord r;
    r.id = long(s.integer(0));
    r.model = s.text(1);
    r.dataset = s.text(2);
    r.coefficients = split(s.text(3));
    r.standard_errors = split(s.text(4));
    r.r2 = s.real(5);
    r.aarep = s.real(6);
    r.observations = int(s.integer(7));
    out.push_back(std::move(r));
  }
  return out;
}

long RunStore::save_calibration(const CalibrationRecord& c) {
  return transaction([&] {
    Statement s(db_,
                "INSERT INTO calibrations (target, proposal, verification, history, created_at) "
                "VALUES (?1, ?2, ?3, ?4, ?5)");
    s.bind(1, c.target_json).bind(2, c.proposal_json).bind(3, c.verification_json);
    s.bind(4, c.history_json).bind(5, now_utc());
    s.step();
    return long(sqlite3_last_insert_rowid(db_));
  });
}

}  // namespace rockcal::db
