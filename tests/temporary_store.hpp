// A run-store path in the temporary directory, per process, whose SQLite files (the database,
// its write-ahead log and shared-memory index) are removed when the owner goes out of scope, so
// a test leaves nothing behind whether it passes or stops at a failed assertion.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace rockcal::testing {

inline void remove_store_files(const std::string& path) {
  std::error_code ignored;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext, ignored);
}

class TemporaryStore {
 public:
  explicit TemporaryStore(const std::string& tag)
      : path_((std::filesystem::temp_directory_path() /
               ("rockcal_" + tag + "_" + std::to_string(::getpid()) + ".db"))
                  .string()) {
    remove_store_files(path_);
  }
  ~TemporaryStore() { remove_store_files(path_); }
  TemporaryStore(const TemporaryStore&) = delete;
  TemporaryStore& operator=(const TemporaryStore&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace rockcal::testing
