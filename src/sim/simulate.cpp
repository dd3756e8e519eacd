// The ray caster: one ray per (beam, azimuth step) of a spinning sensor or per firing of a
// non-repetitive pattern, nearest hit of terrain and objects.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "plane_ground/sim/simulator.h"
#include "sim_internal.h"

namespace plane_ground::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V3 operator*(double s, V3 a) {
  return {s * a.x, s * a.y, s * a.z};
}

// Row-major 3x3 rotation world_from_sensor = Ry(pitch) * Rx(roll).
struct Rot {
  double m[9];
  V3 apply(V3 v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  V3 apply_transposed(V3 v) const {
    return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z,
            m[2] * v.x + m[5] * v.y + m[8] * v.z};
  }
};

Rot mount_rotation(const Mount& mount) {
  const double r = mount.roll_deg * kDegToRad, p = mount.pitch_deg * kDegToRad;
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p);
  // Ry(p) = [cp 0 sp; 0 1 0; -sp 0 cp], Rx(r) = [1 0 0; 0 cr -sr; 0 sr cr]
  const Rot tilt{{cp, sp * sr, sp * cr, 0, cr, -sr, -sp, cp * sr, cp * cr}};
  if (mount.yaw_deg == 0.f) return tilt;  // the same bytes as before yaw existed
  // Rz(y) = [cy -sy 0; sy cy 0; 0 0 1], applied after the tilt.
  const double y = mount.yaw_deg * kDegToRad, cy = std::cos(y), sy = std::sin(y);
  Rot out{};
  for (int row = 0; row < 3; ++row) {
    const double z[3] = {row == 0   ? cy
                         : row == 1 ? sy
                                    : 0.0,
                         row == 0   ? -sy
                         : row == 1 ? cy
                                    : 0.0,
                         row == 2 ? 1.0 : 0.0};
    for (int col = 0; col < 3; ++col)
      out.m[3 * row + col] = z[0] * tilt.m[col] + z[1] * tilt.m[3 + col] + z[2] * tilt.m[6 + col];
  }
  return out;
}

// ---- analytic object intersections: entry distance along a unit ray, or kInf ----------------

double hit_box(const detail::Primitive& b, V3 o, V3 d) {
  // Into the box frame (yaw only), then the slab test.
  const double px = o.x - b.cx, py = o.y - b.cy;
  const double lo[3] = {b.cos_yaw * px + b.sin_yaw * py, -b.sin_yaw * px + b.cos_yaw * py,
                        o.z - b.cz};
  const double ld[3] = {b.cos_yaw * d.x + b.sin_yaw * d.y, -b.sin_yaw * d.x + b.cos_yaw * d.y, d.z};
  const double half[3] = {b.hx, b.hy, b.hz};
  double t0 = -kInf, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(ld[k]) < 1e-12) {
      if (std::fabs(lo[k]) > half[k]) return kInf;
      continue;
    }
    const double inv = 1.0 / ld[k];
    double ta = (-half[k] - lo[k]) * inv, tb = (half[k] - lo[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return t0 > 0 ? t0 : kInf;  // a ray starting inside the box sees no return from it
}

double hit_cylinder(const detail::Primitive& c, V3 o, V3 d) {
  // Vertical cylinder radius hx over z in [hy, hz].
  const double r = c.hx, z0 = c.hy, z1 = c.hz;
  double best = kInf;
  const double px = o.x - c.cx, py = o.y - c.cy;
  const double a = d.x * d.x + d.y * d.y;
  if (a > 1e-12) {
    const double b = px * d.x + py * d.y, cc = px * px + py * py - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z + t * d.z;
      if (t > 0 && z >= z0 && z <= z1) best = t;
    }
  }
  if (std::fabs(d.z) > 1e-12) {
    for (double zc : {z0, z1}) {
      const double t = (zc - o.z) / d.z;
      const double x = px + t * d.x, y = py + t * d.y;
      if (t > 0 && t < best && x * x + y * y <= r * r) best = t;
    }
  }
  return best;
}

double hit_ellipsoid(const detail::Primitive& e, V3 o, V3 d) {
  const V3 p{(o.x - e.cx) / e.hx, (o.y - e.cy) / e.hy, (o.z - e.cz) / e.hz};
  const V3 q{d.x / e.hx, d.y / e.hy, d.z / e.hz};
  const double a = q.x * q.x + q.y * q.y + q.z * q.z;
  const double b = p.x * q.x + p.y * q.y + p.z * q.z;
  const double c = p.x * p.x + p.y * p.y + p.z * p.z - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return kInf;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0 ? t : kInf;
}

double hit_primitive(const detail::Primitive& p, V3 o, V3 d) {
  switch (p.kind) {
    case detail::Primitive::Kind::kBox:
      return hit_box(p, o, d);
    case detail::Primitive::Kind::kCylinder:
      return hit_cylinder(p, o, d);
    case detail::Primitive::Kind::kEllipsoid:
      return hit_ellipsoid(p, o, d);
  }
  return kInf;
}

double footprint_radius(const detail::Primitive& p) {
  switch (p.kind) {
    case detail::Primitive::Kind::kBox:
      return std::hypot(p.hx, p.hy);
    case detail::Primitive::Kind::kCylinder:
      return p.hx;
    case detail::Primitive::Kind::kEllipsoid:
      return std::max(p.hx, p.hy);
  }
  return 0;
}

// Every ray starts at the sensor origin, so a primitive can only be hit by rays whose world azimuth
// lies within the angle its footprint circle subtends: bin primitives by azimuth once per scan and
// test a ray against its bin only (primitive order kept, so ties resolve as without the bins).
class AzimuthBins {
 public:
  static constexpr int kBins = 720;
  AzimuthBins(const std::vector<detail::Primitive>& prims, V3 origin) {
    std::vector<std::vector<std::uint32_t>> bins(kBins);
    for (std::uint32_t i = 0; i < prims.size(); ++i) {
      const double cx = prims[i].cx - origin.x, cy = prims[i].cy - origin.y;
      const double dist = std::hypot(cx, cy), r = footprint_radius(prims[i]) + 1e-3;
      if (dist <= r) {
        for (auto& b : bins) b.push_back(i);
        continue;
      }
      const double centre = std::atan2(cy, cx), half = std::asin(r / dist);
      // One spare bin each side absorbs rounding at the bin edges.
      const int first = bin_of(centre - half) - 1;
      const int count = std::min(kBins, static_cast<int>(std::ceil(half / kPi * kBins)) + 3);
      for (int k = 0; k < count; ++k) bins[(first + k + kBins) % kBins].push_back(i);
    }
    offsets_.assign(kBins + 1, 0);
    for (int b = 0; b < kBins; ++b) offsets_[b + 1] = offsets_[b] + bins[b].size();
    for (auto& b : bins) items_.insert(items_.end(), b.begin(), b.end());
  }
  static int bin_of(double azimuth) {
    int b = static_cast<int>(std::floor((azimuth + kPi) / (2 * kPi) * kBins));
    return ((b % kBins) + kBins) % kBins;
  }
  const std::uint32_t* begin(int bin) const { return items_.data() + offsets_[bin]; }
  const std::uint32_t* end(int bin) const { return items_.data() + offsets_[bin + 1]; }

 private:
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> items_;
};

// First crossing of the ray with the height field before t_max, or kInf.
// The height field is smooth between curb lines, so the ray is split where it crosses them: on each
// piece, sphere tracing with the scene's directional rise bound (safe steps: no crossing skipped,
// exact in one step on flat ground), floored at a minimum step that grows with range, then
// bisection on the bracketing step and a final secant to ~1 mm. Entering a piece below the ground
// means the ray hit the vertical face of a curb at the split.
double march_terrain(const Scene& scene, const std::vector<double>& curbs, V3 o, V3 d,
                     double t_max) {
  auto clearance = [&](double t) {
    return o.z + t * d.z - scene.height_at(o.x + t * d.x, o.y + t * d.y);
  };
  const double rate = scene.max_rise_rate(d.x, d.y) - d.z;  // max clearance lost per metre
  double splits[16];
  int n_splits = 0;
  if (std::fabs(d.y) > 1e-12)
    for (double c : curbs) {
      const double t = (c - o.y) / d.y;
      if (t > 0 && t < t_max && n_splits < 15) splits[n_splits++] = t;
    }
  std::sort(splits, splits + n_splits);
  splits[n_splits++] = t_max;

  double t = 0, f = clearance(0);
  if (f <= 0) return kInf;  // the sensor is under the ground: nothing sensible to return
  for (int piece = 0; piece < n_splits; ++piece) {
    const double t_end = splits[piece];
    if (piece > 0) {
      // Just past the curb line, on its far side.
      const double t_in = t + 1e-6;
      f = clearance(t_in);
      if (f <= 0) return t;  // the curb face
      t = t_in;
    }
    for (int iter = 0; iter < 4096; ++iter) {
      if (rate <= 1e-12) break;  // climbing at least as fast as any slope here: no landing
      const double min_step = 0.05 + 0.005 * t;
      const double t_next = std::min(t + std::max(f / rate, min_step), t_end);
      const double f_next = clearance(t_next);
      if (f_next <= 0) {
        double lo = t, hi = t_next, f_lo = f, f_hi = f_next;
        while (hi - lo > 2e-3) {
          const double mid = 0.5 * (lo + hi), f_mid = clearance(mid);
          if (f_mid > 0) {
            lo = mid;
            f_lo = f_mid;
          } else {
            hi = mid;
            f_hi = f_mid;
          }
        }
        // Secant on the final bracket: exact on planar ground, within the bracket elsewhere.
        return f_lo - f_hi > 0 ? lo + (hi - lo) * f_lo / (f_lo - f_hi) : hi;
      }
      t = t_next;
      f = f_next;
      if (t >= t_end) break;
    }
    t = t_end;
  }
  return kInf;
}

void fail(const char* what) {
  throw std::invalid_argument(std::string("plane_ground::sim::simulate: ") + what);
}

// ---- non-repetitive patterns: the direction fired at time t ----------------------------------

constexpr double kGoldenRatio = 1.6180339887498948482;

double fraction(double x) {
  return x - std::floor(x);
}

// kRosette: two prisms at f1 and f2 Hz, f1 / f2 = golden ratio, f1 + f2 = 500 Hz (the header
// explains the choice: 50 petals of ~42 deg per 0.1 s). Phases from the fractional turns keep full
// precision however far into the pattern t is.
constexpr double kRosettePetalsPerSecond = 500.0;
constexpr double kRosettePrism1Hz = kRosettePetalsPerSecond / kGoldenRatio;
constexpr double kRosettePrism2Hz = kRosettePetalsPerSecond / (kGoldenRatio * kGoldenRatio);

// kMid360: 100 azimuth revolutions per second; the elevation's triangle wave runs 16.618 times as
// fast, so each revolution's zig-zag is shifted by 0.618 of a period from the previous one.
constexpr double kMid360RevolutionsPerSecond = 100.0;
constexpr double kMid360ElevationHz = kMid360RevolutionsPerSecond * (16.0 + kGoldenRatio - 1.0);

struct AzimuthElevation {
  double azimuth_deg, elevation_deg;  // sensor frame: azimuth from +x towards +y, elevation up
};

AzimuthElevation pattern_direction(const SensorModel& sensor, double t) {
  const double half_fov = 0.5 * sensor.horizontal_fov_deg;
  const double el_lo = sensor.elevation_min_deg, el_hi = sensor.elevation_max_deg;
  if (sensor.pattern == ScanPattern::kRosette) {
    const double p1 = 2 * kPi * fraction(kRosettePrism1Hz * t);
    const double p2 = 2 * kPi * fraction(kRosettePrism2Hz * t);
    const double offset_x = 0.5 * (std::cos(p1) + std::cos(p2));  // in [-1, 1], |offset| <= 1
    const double offset_y = 0.5 * (std::sin(p1) - std::sin(p2));
    return {offset_x * half_fov, 0.5 * (el_lo + el_hi) + offset_y * 0.5 * (el_hi - el_lo)};
  }
  // kMid360: clockwise from the left edge of the field, as the spinning sensors' columns run.
  const double sweep = fraction(kMid360RevolutionsPerSecond * t);
  const double triangle = 1.0 - std::fabs(2.0 * fraction(kMid360ElevationHz * t) - 1.0);  // [0, 1]
  return {half_fov - 2.0 * half_fov * sweep, el_lo + (el_hi - el_lo) * triangle};
}

V3 unit_direction(double azimuth_rad, double elevation_rad) {
  const double ce = std::cos(elevation_rad);
  return {ce * std::cos(azimuth_rad), ce * std::sin(azimuth_rad), std::sin(elevation_rad)};
}

// ---- casting one ray ---------------------------------------------------------------------------

// One return: a point in the sensor frame and its label.
struct Return {
  V3 point;
  std::uint32_t label;
};

// Everything a ray needs that is the same for the whole scan; cast() is the per-ray work, shared by
// the spinning grid and the patterns.
class RayCaster {
 public:
  RayCaster(const Scene& scene, const SensorModel& sensor, const Mount& mount)
      : scene_(scene),
        sensor_(sensor),
        rot_(mount_rotation(mount)),
        origin_{mount.x_m, mount.y_m, scene.height_at(mount.x_m, mount.y_m) + mount.height_m},
        world_up_in_sensor_(rot_.apply_transposed({0, 0, 1})),
        bins_(scene.primitives(), origin_),
        curbs_(scene.curb_offsets()) {}

  // Casts the ray of unit sensor-frame direction ds, its random draws keyed on ray_key; false when
  // it gives no return (nothing in range, the ego vehicle, or a dropout).
  bool cast(V3 ds, std::uint64_t ray_key, Return* out) const {
    const auto& prims = scene_.primitives();
    const double min_r = sensor_.min_range_m, max_r = sensor_.max_range_m;
    const V3 dw = rot_.apply(ds);  // world frame
    detail::CounterRng rng(ray_key);

    // Objects (via the ray's azimuth bin), then terrain only up to the nearest object.
    double t_hit = kInf;
    const detail::Primitive* hit = nullptr;
    const int bin = AzimuthBins::bin_of(std::atan2(dw.y, dw.x));
    for (const std::uint32_t* it = bins_.begin(bin); it != bins_.end(bin); ++it) {
      const auto& p = prims[*it];
      const double t = hit_primitive(p, origin_, dw);
      if (t >= t_hit) continue;
      if (p.transmission > 0.f) {
        detail::CounterRng leaf(ray_key ^ detail::mix64(0x1eaf0000ull + *it));
        if (leaf.uniform() < p.transmission) continue;  // through a gap in the foliage
      }
      t_hit = t;
      hit = &p;
    }
    bool ground = false;
    if (scene_.has_ground()) {
      const double t = march_terrain(scene_, curbs_, origin_, dw, std::min(t_hit, max_r));
      if (t < t_hit) {
        t_hit = t;
        hit = nullptr;
        ground = true;
      }
    }
    // Draws in a fixed order whatever the outcome, so one ray's result never shifts another's.
    const double u_drop = rng.uniform(), noise = rng.gaussian(), u_refl = rng.uniform(),
                 u_depth = rng.uniform();
    if (!(t_hit <= max_r) || t_hit < min_r) return false;
    if (hit != nullptr && !hit->returns) return false;
    if (u_drop < sensor_.dropout_probability) return false;

    const double range = t_hit + sensor_.range_noise_m * noise;
    if (ground && u_refl < scene_.reflection_fraction()) {
      out->label = label::kOutlier;
      const double depth = 0.5 + 2.5 * u_depth;  // metres below the ground
      const double t_long = dw.z < 0 ? t_hit + depth / -dw.z : kInf;
      if (t_long <= max_r) {
        out->point = (t_long + sensor_.range_noise_m * noise) * ds;
      } else {  // straight down from the ground point
        out->point = range * ds + (-depth) * world_up_in_sensor_;
      }
    } else {
      // Looked up 0.1 mm further along the ray so that a curb's vertical face takes the label of
      // the raised side it belongs to.
      const V3 w = origin_ + (t_hit + 1e-4) * dw;
      out->label = ground ? scene_.ground_label(static_cast<float>(w.x), static_cast<float>(w.y))
                          : hit->label;
      out->point = range * ds;
    }
    return true;
  }

 private:
  const Scene& scene_;
  const SensorModel& sensor_;
  const Rot rot_;
  const V3 origin_;
  const V3 world_up_in_sensor_;
  const AzimuthBins bins_;
  const std::vector<double> curbs_;
};

// The stream of ray `index` (a grid cell, or a pattern's firing number) under `seed`.
std::uint64_t ray_key(std::uint64_t seed, std::uint64_t index) {
  return detail::mix64(seed ^ detail::mix64(index));
}

void append_return(Scan& scan, const Return& r) {
  scan.xyz.insert(scan.xyz.end(), {static_cast<float>(r.point.x), static_cast<float>(r.point.y),
                                   static_cast<float>(r.point.z)});
  scan.labels.push_back(r.label);
}

// One ray per (beam, azimuth step); ray index = beam * azimuth_steps + column.
Scan simulate_spinning(const RayCaster& caster, const SensorModel& sensor, std::uint64_t seed) {
  const int rows = static_cast<int>(sensor.beam_elevations_deg.size());
  const int cols = sensor.azimuth_steps;
  // Column j at half_fov - 2 half_fov j / cols (radians): exactly pi - 2 pi j / cols for the full
  // circle, as before the field was configurable (pi * 1.0 == pi), so full-circle scans are
  // unchanged bit for bit.
  const double half_fov = kPi * (static_cast<double>(sensor.horizontal_fov_deg) / 360.0);
  std::vector<double> cos_az(cols), sin_az(cols);
  for (int j = 0; j < cols; ++j) {
    const double az = half_fov - 2.0 * half_fov * j / cols;
    cos_az[j] = std::cos(az);
    sin_az[j] = std::sin(az);
  }

  Scan scan;
  const std::size_t n_rays = static_cast<std::size_t>(rows) * cols;
  if (sensor.organized) {
    scan.xyz.assign(3 * n_rays, std::numeric_limits<float>::quiet_NaN());
    scan.labels.assign(n_rays, label::kUnlabeled);
  } else {
    scan.xyz.reserve(3 * n_rays / 2);
    scan.labels.reserve(n_rays / 2);
  }
  Return r;
  for (int i = 0; i < rows; ++i) {
    const double el = sensor.beam_elevations_deg[i] * kDegToRad;
    const double ce = std::cos(el), se = std::sin(el);
    for (int j = 0; j < cols; ++j) {
      const std::size_t ray = static_cast<std::size_t>(i) * cols + j;
      const V3 ds{ce * cos_az[j], ce * sin_az[j], se};  // sensor frame
      if (!caster.cast(ds, ray_key(seed, ray), &r)) continue;
      if (sensor.organized) {
        scan.xyz[3 * ray] = static_cast<float>(r.point.x);
        scan.xyz[3 * ray + 1] = static_cast<float>(r.point.y);
        scan.xyz[3 * ray + 2] = static_cast<float>(r.point.z);
        scan.labels[ray] = r.label;
      } else {
        append_return(scan, r);
      }
    }
  }
  if (sensor.organized) {
    scan.width = static_cast<std::uint32_t>(cols);
    scan.height = static_cast<std::uint32_t>(rows);
  } else {
    scan.width = static_cast<std::uint32_t>(scan.labels.size());
  }
  return scan;
}

// One ray per firing: ray k of the scan is firing n = first + k of the endless pattern, fired at
// t = n / points_per_second, its draws keyed on n (see SensorModel::frame_start_s).
Scan simulate_pattern(const RayCaster& caster, const SensorModel& sensor, std::uint64_t seed) {
  const double rate = sensor.points_per_second;
  const std::uint64_t first = static_cast<std::uint64_t>(std::llround(sensor.frame_start_s * rate));
  const std::size_t n_rays = sensor.ray_count();

  Scan scan;
  scan.xyz.reserve(3 * n_rays / 2);
  scan.labels.reserve(n_rays / 2);
  Return r;
  for (std::size_t k = 0; k < n_rays; ++k) {
    const std::uint64_t firing = first + k;
    const AzimuthElevation dir = pattern_direction(sensor, static_cast<double>(firing) / rate);
    const V3 ds = unit_direction(dir.azimuth_deg * kDegToRad, dir.elevation_deg * kDegToRad);
    if (caster.cast(ds, ray_key(seed, firing), &r)) append_return(scan, r);
  }
  scan.width = static_cast<std::uint32_t>(scan.labels.size());
  return scan;
}

}  // namespace

Scan simulate(const Scene& scene, const SensorModel& sensor, const Mount& mount,
              std::uint64_t seed) {
  sensor.validate();
  if (!(std::isfinite(mount.height_m) && mount.height_m > 0.f)) fail("mount.height_m must be > 0");
  if (!std::isfinite(mount.roll_deg) || !std::isfinite(mount.pitch_deg) ||
      !std::isfinite(mount.yaw_deg) || !std::isfinite(mount.x_m) || !std::isfinite(mount.y_m))
    fail("mount.roll_deg, pitch_deg, yaw_deg, x_m and y_m must be finite");

  const RayCaster caster(scene, sensor, mount);
  return sensor.pattern == ScanPattern::kSpinning ? simulate_spinning(caster, sensor, seed)
                                                  : simulate_pattern(caster, sensor, seed);
}

Scan simulate(const Scenario& s, std::uint64_t seed) {
  return simulate(s.scene, s.sensor, s.mount, seed);
}

Scan simulate_merged(const Scene& scene, const std::vector<MountedSensor>& sensors,
                     std::uint64_t seed) {
  if (sensors.empty()) fail("simulate_merged needs at least one sensor");
  Scan merged;
  const double ground_at_origin = scene.height_at(0, 0);
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    SensorModel sensor = sensors[k].sensor;
    sensor.organized = false;  // a merged cloud has no rows
    const Mount& mount = sensors[k].mount;
    Scan scan;
    try {
      scan = simulate(scene, sensor, mount, seed + k);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("plane_ground::sim::simulate_merged: sensor " +
                                  std::to_string(k) + ": " + e.what());
    }
    // Into the vehicle frame: rotate by the mount, then move to where the sensor sits.
    const Rot rot = mount_rotation(mount);
    const V3 offset{mount.x_m, mount.y_m,
                    scene.height_at(mount.x_m, mount.y_m) + mount.height_m - ground_at_origin};
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const V3 p = rot.apply({scan.xyz[3 * i], scan.xyz[3 * i + 1], scan.xyz[3 * i + 2]});
      merged.xyz.insert(merged.xyz.end(),
                        {static_cast<float>(p.x + offset.x), static_cast<float>(p.y + offset.y),
                         static_cast<float>(p.z + offset.z)});
    }
    merged.labels.insert(merged.labels.end(), scan.labels.begin(), scan.labels.end());
  }
  merged.width = static_cast<std::uint32_t>(merged.labels.size());
  merged.height = 1;
  return merged;
}

Scan simulate(const MergedScenario& s, std::uint64_t seed) {
  return simulate_merged(s.scene, s.sensors, seed);
}

}  // namespace plane_ground::sim
