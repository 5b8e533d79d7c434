#include "output_dir.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <filesystem>
#include <system_error>

#include "scene_file.hpp"

namespace rockcal::cli {
namespace fs = std::filesystem;

namespace {

bool writable(const fs::path& p) { return ::access(p.c_str(), W_OK | X_OK) == 0; }

// The nearest part of path that exists (path itself, or a parent), and whether it is a folder.
fs::path nearest_existing(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  while (!p.empty() && !fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  return p;
}

void check_creatable(const std::string& flag, const fs::path& folder) {
  const fs::path existing = nearest_existing(folder);
  std::error_code ec;
  if (!fs::is_directory(existing, ec))
    throw InputError(flag + " " + folder.string() + ": " + existing.string() +
                     " is a file, so the output folder cannot be created there");
  if (!writable(existing))
    throw InputError(flag + " " + folder.string() + ": " + existing.string() +
                     " is not writable (permissions, a read-only or immutable folder), so "
                     "nothing can be written there");
}

}  // namespace

void check_output_dir(const std::string& flag, const std::string& path,
                      std::initializer_list<const char*> files) {
  if (path.empty()) throw InputError(flag + " is empty: give an output folder");
  std::error_code ec;
  const fs::path dir(path);
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(flag + " " + path +
                     ": cannot create the output folder (it exists and is not a folder)");
  check_creatable(flag, dir);
  for (const char* name : files) {
    const fs::path file = dir / name;
    if (!fs::exists(fs::symlink_status(file, ec))) continue;
    if (fs::is_directory(file, ec))
      throw InputError(flag + " " + path + ": " + file.string() +
                       " is a folder, where this command writes a file");
    if (::access(file.c_str(), W_OK) != 0)
      throw InputError(flag + " " + path + ": " + file.string() +
                       " exists and cannot be overwritten (" + std::strerror(errno) +
                       "; permissions or an immutable file)");
  }
}

void check_output_file(const std::string& flag, const std::string& path) {
  if (path.empty()) throw InputError(flag + " is empty: give an output file");
  std::error_code ec;
  const fs::path file(path);
  if (fs::is_directory(file, ec))
    throw InputError(flag + " " + path + " is a folder; give the file to write");
  if (fs::exists(file, ec)) {
    if (::access(file.c_str(), W_OK) != 0)
      throw InputError(flag + " " + path + " exists and cannot be overwritten (" +
                       std::strerror(errno) + "; permissions or an immutable file)");
    return;
  }
  check_creatable(flag, file.has_parent_path() ? file.parent_path() : fs::path("."));
}

void make_output_dir(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path, ec))
    throw OutputError("cannot create the output folder " + path +
                      (ec ? " (" + ec.message() + ")" : std::string(" (not a folder)")));
}

OutputFile::OutputFile(const std::string& path) : path_(path) {
  const fs::path p(path);
  if (p.has_parent_path()) make_output_dir(p.parent_path().string());
  stream_.open(path, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    closed_ = true;
    throw OutputError("cannot write " + path + " (" + std::strerror(errno) + ")");
  }
  stream_.precision(10);
}

void OutputFile::close() {
  if (closed_) return;
  closed_ = true;
  stream_.close();
  if (stream_.fail()) throw OutputError("writing " + path_ + " failed (disk full or I/O error)");
}

OutputFile::~OutputFile() noexcept(false) {
  if (closed_) return;
  if (std::uncaught_exceptions() > 0) {
    closed_ = true;
    stream_.close();
    return;
  }
  close();
}

void write_output_file(const std::string& path, const std::string& text) {
  OutputFile f(path);
  f << text;
  f.close();
}

}  // namespace rockcal::cli
