/// @file eval/perturb.h
/// @brief The mount perturbations a ground segmenter must survive: a wrong sensor height, a cloud
/// in a vehicle frame, a raised origin, pitch, roll, yaw, an upside-down sensor, dropped points.
/// Applied to real labelled scans on the fly by the tests, plane_ground_eval --perturb and
/// bench/compare_peers.py --perturb (which implements the same definitions in Python).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace plane_ground::eval {

/// One perturbation of a scan and of what a method is told about it. Applied in this order:
/// points dropped, rotated about the sensor by Rz(yaw) Ry(pitch) Rx(roll), turned upside down,
/// shifted in z.
struct Perturbation {
  std::string name;                  ///< e.g. "pitch10", "vehicle_frame"
  float told_height_offset_m = 0.f;  ///< added to the nominal sensor height the method is told (m)
  float shift_heights = 0.f;         ///< z += this x the nominal height (1: a vehicle frame, ground
                                     ///< at z = 0 under the sensor)
  float shift_m = 0.f;               ///< z += this (m; -0.8: the origin raised 0.8 m)
  float roll_deg = 0.f;              ///< rotation about x (degrees)
  float pitch_deg = 0.f;             ///< rotation about y (degrees)
  float yaw_deg = 0.f;               ///< rotation about z (degrees)
  bool upside_down = false;          ///< (x, y, z) -> (x, -y, -z): the sensor turned over about x
  float drop_fraction = 0.f;         ///< share of the points dropped, [0, 1)

  /// The sensor height (m) a method is told: nominal + told_height_offset_m.
  float told_height(float nominal_height_m) const {
    return nominal_height_m + told_height_offset_m;
  }
};

/// The suite of the mount issue, "none" first: told height -1.0, -0.5, +0.5, +0.8, +1.5 m;
/// vehicle_frame; origin_raised_0.8; pitch -10, 3, 6, 10, 15, 20, 30; roll 5, 10, 20; yaw90;
/// upside_down; drop50, drop90.
const std::vector<Perturbation>& standard_perturbations();

/// The standard perturbation called `name`. @throws std::invalid_argument naming the known ones.
const Perturbation& find_perturbation(const std::string& name);

/// Whether point `index` survives a drop of `drop_fraction`: a splitmix64 hash of the index read
/// as a number in [0, 1) is at or above the fraction. The same test in Python keeps the same
/// points.
bool keeps_point(std::uint64_t index, float drop_fraction);

/// Applies `p` to points of `stride` floats each (x, y, z first; the others are kept) and drops
/// the matching entries of `labels` (empty labels: none).
/// @throws std::invalid_argument if stride < 3 or the sizes do not match.
void apply_perturbation(const Perturbation& p, float nominal_height_m, std::size_t stride,
                        std::vector<float>& points, std::vector<std::uint32_t>& labels);

}  // namespace plane_ground::eval
