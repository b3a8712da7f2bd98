// Helpers shared by the fuzz targets (tests/fuzz/README.md): an input as a file, for the
// readers that only take a path (fuzz_sample.hpp: an input as a contract sample).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace autotrans::fuzz {

// A directory of this process's own (removed at exit), where inputs become files.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/autotrans-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    std::filesystem::path made(pattern);
    static const std::filesystem::path to_remove = made;
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(to_remove, ignored);
    });
    return made;
  }();
  return dir;
}

// Writes the input to `name` in work_dir() (the same file every run) and returns its path.
inline std::string as_file(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path path = work_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();
  return path.string();
}

}  // namespace autotrans::fuzz
