/// @file cli.h
/// @brief Small command-line helpers shared by the tools: strict number parsing and an error type
/// whose message is printed as is, with the usage hint.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace plane_ground::tools {

/// A mistake on the command line (exit code 2, as most Unix tools do).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The value after option `argv[i]`; advances i. @throws UsageError when it is missing.
inline std::string option_value(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw UsageError(std::string(argv[i]) + " needs a value");
  return argv[++i];
}

/// A finite float, all of `text`. @throws UsageError naming the option.
inline float parse_float(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw UsageError(option + ": '" + text + "' is not a finite number");
  return v;
}

/// An integer in [lo, hi], all of `text`. @throws UsageError naming the option.
inline long parse_int(const std::string& option, const std::string& text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw UsageError(option + ": '" + text + "' is not an integer in [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace plane_ground::tools
