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

}  // namespace rockcal::cli
