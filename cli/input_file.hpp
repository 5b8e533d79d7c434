// Reading a user's input file (scene, rock, coefficients, case list, CSV) whole, with limits: a
// device (/dev/zero), a folder or a file larger than any real input is refused with the file
// named, instead of hanging or eating memory.
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <string>

namespace rockcal::cli {

// Input files are text of at most this many bytes (a 2000-row CSV is ~100 kB).
constexpr std::size_t kMaxInputBytes = 16u << 20;

// The file's bytes; throws InputError naming the file when it is not a readable regular file of
// at most kMaxInputBytes, or holds a NUL byte (not text).
std::string read_input_file(const std::string& path);

// read_input_file + TOML parse; a syntax error names the file and line.
toml::table parse_toml_file(const std::string& path);

}  // namespace rockcal::cli
