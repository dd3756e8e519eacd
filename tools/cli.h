/// @file cli.h
/// @brief Small command-line helpers shared by the tools: strict number parsing and an error type
/// whose message is printed as is, with the usage hint.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include <pcl/console/print.h>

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

/// The tools' main(): `-h` / `--help` anywhere prints `usage(std::cout)` and exits 0; otherwise
/// `run(parse(argc, argv))`, where a bad command line (UsageError) exits 2 and any other error 1,
/// each with one line "NAME: message" on stderr.
template <typename Usage, typename Parse, typename Run>
int run_tool(const char* name, int argc, char** argv, Usage&& usage, Parse&& parse, Run&& run) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    }
  }
  // PCL's readers log warnings for ordinary files (e.g. unknown fields); errors still show.
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  try {
    return run(parse(argc, argv));
  } catch (const UsageError& e) {
    std::cerr << name << ": " << e.what() << "\n(see " << name << " --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace plane_ground::tools
