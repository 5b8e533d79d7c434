#include "input_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "flags.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {

std::string read_input_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const std::string why = missing_file_reason(path); !why.empty()) throw InputError(why);
  const auto st = fs::status(path, ec);
  if (!fs::is_regular_file(st))
    throw InputError(path + ": not a regular file (a folder or a device is not an input file)");
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read (" + ec.message() + ")");
  if (size > kMaxInputBytes)
    throw InputError(path + ": " + std::to_string(size) + " bytes, larger than the " +
                     std::to_string(kMaxInputBytes >> 20) + " MiB an input file may have");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot read");
  std::string text(size, '\0');
  f.read(text.data(), std::streamsize(size));
  text.resize(std::size_t(f.gcount()));
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": holds NUL bytes, so it is not a text file");
  return text;
}

toml::table parse_toml_file(const std::string& path) {
  const std::string text = read_input_file(path);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << path << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(m.str());
  }
}

}  // namespace rockcal::cli
