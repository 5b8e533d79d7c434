// Output folders are made (or refused) before any work or any store file is touched, so a bad
// --out costs nothing and leaves nothing behind.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include "scene_file.hpp"

namespace rockcal::cli {

inline void prepare_output_dir(const std::string& flag, const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path))
    throw InputError(flag + " " + path + ": cannot create the output folder (" +
                     (ec ? ec.message() : std::string("not a folder")) + ")");
}

}  // namespace rockcal::cli
