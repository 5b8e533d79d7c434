// Opening a stored study for reading (fit --study, regress): the store must exist (a missing
// file is never created) and hold the study; otherwise the refusal names the flag.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "rockcal/db/run_store.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {

struct OpenStudy {
  std::unique_ptr<db::RunStore> store;
  long id = 0;
  std::string path;
};

inline OpenStudy open_study(const std::string& db_flag, const std::string& study) {
  OpenStudy s;
  s.path = db_flag.empty() ? db::RunStore::default_path() : db_flag;
  if (!std::filesystem::exists(s.path))
    throw InputError("--db " + s.path + ": no such run store, so no study " + study);
  s.store = std::make_unique<db::RunStore>(s.path);
  const auto id = s.store->find_study(study);
  if (!id) throw InputError("--study " + study + ": no such study in " + s.path);
  s.id = *id;
  return s;
}

// The part of a study's name that says which scene file it ran: the path relative to the working
// directory in normal form, so `data/s.toml`, `./data/s.toml` and its absolute path name one
// study (runs are keyed by content either way; the name only groups them).
inline std::string scene_label(const std::string& scene_path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::path(scene_path).lexically_normal();
  if (p.is_absolute()) {
    const std::filesystem::path relative = std::filesystem::proximate(p, ec);
    if (!ec && !relative.empty()) p = relative;
  }
  return p.generic_string();
}

}  // namespace rockcal::cli
