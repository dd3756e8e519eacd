/// @file io/params_yaml.h
/// @brief Parameter structs to and from YAML, for the tools' `--config` and `--print-config`.
///
/// The YAML is a mapping whose keys are the struct's field names (nested for `layout`, whose
/// `zones` is a list of {outer_radius_m, rings, sectors}). Reading starts from the values already
/// in the struct, so a file may set only the fields it changes. Every written field carries its
/// unit and meaning in a comment, and writing then reading gives identical values (floats are
/// written with 9 significant digits, which round-trips IEEE single precision exactly).
///
/// yaml-cpp is an implementation detail: this header needs nothing but the standard library and the
/// parameter headers.
#pragma once

#include <string>

#include <plane_ground/baseline_params.h>
#include <plane_ground/plane_fit_params.h>

namespace plane_ground::io {

/// The full YAML of `params` (every field, its unit and meaning in a comment).
std::string to_yaml(const PlaneFitParams& params);

/// Overlays the fields set in `yaml_text` onto `params`, then validates the result.
/// @param source names the text in error messages (usually the file name)
/// @throws std::invalid_argument naming the source, the key (dotted path, e.g.
///         `layout.zones[1].rings`) and the problem, for malformed YAML, an unknown key, a value of
///         the wrong type or out of range, or parameters that fail validate(); `params` is then
///         unchanged.
void from_yaml(const std::string& yaml_text, PlaneFitParams& params,
               const std::string& source = "<yaml>");

/// The full YAML of RANSAC's parameters (method `ransac`).
std::string to_yaml(const RansacParams& params);
/// As from_yaml(const std::string&, PlaneFitParams&, const std::string&).
void from_yaml(const std::string& yaml_text, RansacParams& params,
               const std::string& source = "<yaml>");

/// The full YAML of GPF's / R-GPF's parameters (methods `gpf`, `rgpf`).
std::string to_yaml(const GpfParams& params);
/// As from_yaml(const std::string&, PlaneFitParams&, const std::string&).
void from_yaml(const std::string& yaml_text, GpfParams& params,
               const std::string& source = "<yaml>");

/// Reads a whole file into a string. @throws std::runtime_error naming the file if unreadable.
std::string read_text_file(const std::string& path);

}  // namespace plane_ground::io
