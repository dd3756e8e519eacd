// Shared by the file harnesses: the fuzzer's bytes as a file the readers can open by name.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

namespace plane_ground::fuzz {

/// Writes `size` bytes to a per-process file with extension `ext` and returns its path. The
/// readers take paths (and read_cloud() goes by the extension), so a file it is; it lives in
/// TMPDIR (default /tmp) and is overwritten by every input.
inline std::string bytes_as_file(const std::uint8_t* data, std::size_t size, const char* ext) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string path = std::string(tmp && *tmp ? tmp : "/tmp") + "/plane_ground_fuzz_" +
                           std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();  // the harness's own environment is broken, not the code under test
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

/// A harness's own assertion: abort, so libFuzzer saves the input as a crash.
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz check failed: %s\n", what);
    std::abort();
  }
}

}  // namespace plane_ground::fuzz
