// Scene builder and the exact terrain height field (ground truth for the simulator's labels).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "plane_ground/sim/simulator.h"
#include "sim_internal.h"

namespace plane_ground::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Objects are sunk this far below the lowest terrain under them so that a slope leaves no gap.
constexpr double kSinkM = 0.2;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("plane_ground::sim::Scene::") + what);
}
bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

bool is_ground_label(std::uint32_t l) {
  return l == label::kRoad || l == label::kParking || l == label::kSidewalk ||
         l == label::kOtherGround || l == 60 || l == label::kTerrain;
}

// ---- terrain --------------------------------------------------------------------------------

Scene& Scene::add_terrain(detail::TerrainPiece piece) {
  has_ground_ = true;
  terrain_.push_back(std::move(piece));
  return *this;
}

Scene& Scene::flat_ground(std::uint32_t ground_label) {
  has_ground_ = true;
  base_label_ = ground_label;
  return *this;
}

Scene& Scene::slope(float angle_deg, float start_m, float direction_deg) {
  require(finite(angle_deg) && std::fabs(angle_deg) < 80.f,
          "slope: angle_deg must be in (-80, 80)");
  require(finite(start_m) && finite(direction_deg),
          "slope: start_m and direction_deg must be finite");
  detail::TerrainPiece p;
  p.kind = detail::TerrainPiece::Kind::kSlope;
  p.a = std::tan(angle_deg * kDegToRad);
  p.b = start_m;
  p.c = std::cos(direction_deg * kDegToRad);
  p.d = std::sin(direction_deg * kDegToRad);
  return add_terrain(std::move(p));
}

Scene& Scene::rolling_hills(float amplitude_m, float wavelength_m, std::uint64_t seed) {
  require(finite(amplitude_m) && amplitude_m >= 0.f, "rolling_hills: amplitude_m must be >= 0");
  require(finite(wavelength_m) && wavelength_m > 0.f, "rolling_hills: wavelength_m must be > 0");
  detail::TerrainPiece p;
  p.kind = detail::TerrainPiece::Kind::kHills;
  detail::CounterRng rng(detail::mix64(seed ^ 0x68696c6c73ull));
  constexpr int kWaves = 4;
  double weight_sum = 0;
  for (int i = 0; i < kWaves; ++i) {
    const double dir = 2.0 * kPi * rng.uniform();
    const double lambda = wavelength_m * (0.7 + 0.6 * rng.uniform());
    const double k = 2.0 * kPi / lambda;
    const double phase = 2.0 * kPi * rng.uniform();
    const double weight = 0.5 + rng.uniform();
    p.waves.insert(p.waves.end(), {k * std::cos(dir), k * std::sin(dir), phase, weight});
    weight_sum += weight;
  }
  p.a = amplitude_m / weight_sum;  // sum of weighted sines, so |h| <= amplitude
  return add_terrain(std::move(p));
}

Scene& Scene::ramp(float start_x_m, float end_x_m, float height_m) {
  require(finite(start_x_m) && finite(end_x_m) && end_x_m > start_x_m,
          "ramp: end_x_m must be > start_x_m (both finite)");
  require(finite(height_m), "ramp: height_m must be finite");
  detail::TerrainPiece p;
  p.kind = detail::TerrainPiece::Kind::kRamp;
  p.a = start_x_m;
  p.b = end_x_m;
  p.c = height_m;
  return add_terrain(std::move(p));
}

Scene& Scene::pothole(float cx_m, float cy_m, float radius_m, float depth_m) {
  require(finite(cx_m) && finite(cy_m), "pothole: centre must be finite");
  require(finite(radius_m) && radius_m > 0.f, "pothole: radius_m must be > 0");
  require(finite(depth_m), "pothole: depth_m must be finite");
  detail::TerrainPiece p;
  p.kind = detail::TerrainPiece::Kind::kPothole;
  p.a = cx_m;
  p.b = cy_m;
  p.c = radius_m;
  p.d = depth_m;
  return add_terrain(std::move(p));
}

Scene& Scene::curb(float y_offset_m, float height_m, std::uint32_t sidewalk_label) {
  require(finite(y_offset_m) && y_offset_m != 0.f, "curb: y_offset_m must be finite and non-zero");
  require(finite(height_m), "curb: height_m must be finite");
  detail::TerrainPiece p;
  p.kind = detail::TerrainPiece::Kind::kCurb;
  p.a = y_offset_m;
  p.b = height_m;
  p.label = sidewalk_label;
  return add_terrain(std::move(p));
}

Scene& Scene::ground_patch(float x0_m, float y0_m, float x1_m, float y1_m,
                           std::uint32_t ground_label) {
  require(finite(x0_m) && finite(y0_m) && finite(x1_m) && finite(y1_m),
          "ground_patch: corners must be finite");
  has_ground_ = true;
  patches_.push_back({std::min<double>(x0_m, x1_m), std::min<double>(y0_m, y1_m),
                      std::max<double>(x0_m, x1_m), std::max<double>(y0_m, y1_m), ground_label});
  return *this;
}

Scene& Scene::reflections(float fraction) {
  require(finite(fraction) && fraction >= 0.f && fraction <= 1.f,
          "reflections: fraction must be in [0, 1]");
  reflection_fraction_ = fraction;
  return *this;
}

double Scene::height_at(double x, double y) const {
  using Kind = detail::TerrainPiece::Kind;
  double h = 0;
  for (const auto& p : terrain_) {
    switch (p.kind) {
      case Kind::kSlope:
        h += p.a * std::max(0.0, x * p.c + y * p.d - p.b);
        break;
      case Kind::kHills: {
        double s = 0;
        for (std::size_t i = 0; i + 3 < p.waves.size(); i += 4)
          s += p.waves[i + 3] * std::sin(p.waves[i] * x + p.waves[i + 1] * y + p.waves[i + 2]);
        h += p.a * s;
        break;
      }
      case Kind::kRamp:
        h += p.c * std::clamp((x - p.a) / (p.b - p.a), 0.0, 1.0);
        break;
      case Kind::kPothole: {
        const double d = std::hypot(x - p.a, y - p.b);
        if (d < p.c) h -= p.d * 0.5 * (1.0 + std::cos(kPi * d / p.c));
        break;
      }
      case Kind::kCurb:
        if (p.a > 0 ? y > p.a : y < p.a) h += p.b;
        break;
    }
  }
  return h;
}

double Scene::max_rise_rate(double dx, double dy) const {
  using Kind = detail::TerrainPiece::Kind;
  double rate = 0;
  for (const auto& p : terrain_) {
    switch (p.kind) {
      case Kind::kSlope:  // rises only when heading up the slope
        rate += std::max(0.0, p.a * (p.c * dx + p.d * dy));
        break;
      case Kind::kHills:
        for (std::size_t i = 0; i + 3 < p.waves.size(); i += 4)
          rate += p.a * p.waves[i + 3] * std::fabs(p.waves[i] * dx + p.waves[i + 1] * dy);
        break;
      case Kind::kRamp:
        rate += std::max(0.0, p.c / (p.b - p.a) * dx);
        break;
      case Kind::kPothole:  // the bowl's steepest wall, pi d / 2r, in any direction
        rate += kPi * std::fabs(p.d) / (2.0 * p.c) * std::hypot(dx, dy);
        break;
      case Kind::kCurb:  // a step, handled by splitting rays at curb_offsets()
        break;
    }
  }
  return rate;
}

std::vector<double> Scene::curb_offsets() const {
  std::vector<double> out;
  for (const auto& p : terrain_)
    if (p.kind == detail::TerrainPiece::Kind::kCurb) out.push_back(p.a);
  return out;
}

float Scene::terrain_height(float x_m, float y_m) const {
  return static_cast<float>(height_at(x_m, y_m));
}

std::uint32_t Scene::ground_label(float x_m, float y_m) const {
  if (!has_ground_) return label::kUnlabeled;
  const double x = x_m, y = y_m;
  for (auto it = patches_.rbegin(); it != patches_.rend(); ++it)
    if (x >= it->x0 && x <= it->x1 && y >= it->y0 && y <= it->y1) return it->label;
  std::uint32_t best = base_label_;
  double best_offset = 0;
  for (const auto& p : terrain_) {
    if (p.kind != detail::TerrainPiece::Kind::kCurb) continue;
    const bool beyond = p.a > 0 ? y > p.a : y < p.a;
    if (beyond && std::fabs(p.a) > best_offset) {
      best_offset = std::fabs(p.a);
      best = p.label;
    }
  }
  return best;
}

// ---- objects --------------------------------------------------------------------------------

double Scene::footprint_base(double cx, double cy, double radius) const {
  double lo = height_at(cx, cy);
  for (int i = 0; i < 8; ++i) {
    const double a = kPi * i / 4.0;
    lo = std::min(lo, height_at(cx + radius * std::cos(a), cy + radius * std::sin(a)));
  }
  return lo - kSinkM;
}

Scene& Scene::add_box(double cx, double cy, double z0, double z1, double length, double width,
                      double yaw_rad, std::uint32_t object_label) {
  detail::Primitive p;
  p.kind = detail::Primitive::Kind::kBox;
  p.cx = cx;
  p.cy = cy;
  p.cz = 0.5 * (z0 + z1);
  p.hx = 0.5 * length;
  p.hy = 0.5 * width;
  p.hz = 0.5 * (z1 - z0);
  p.cos_yaw = std::cos(yaw_rad);
  p.sin_yaw = std::sin(yaw_rad);
  p.label = object_label;
  primitives_.push_back(p);
  return *this;
}

Scene& Scene::box(float cx_m, float cy_m, float length_m, float width_m, float height_m,
                  float yaw_deg, std::uint32_t object_label) {
  require(finite(cx_m) && finite(cy_m) && finite(yaw_deg), "box: centre and yaw must be finite");
  require(length_m > 0.f && width_m > 0.f && height_m > 0.f && finite(length_m) &&
              finite(width_m) && finite(height_m),
          "box: length_m, width_m and height_m must be > 0");
  const double g = height_at(cx_m, cy_m);
  const double base = footprint_base(cx_m, cy_m, 0.5 * std::hypot(length_m, width_m));
  return add_box(cx_m, cy_m, base, g + height_m, length_m, width_m, yaw_deg * kDegToRad,
                 object_label);
}

Scene& Scene::wall(float x0_m, float y0_m, float x1_m, float y1_m, float height_m,
                   float thickness_m, std::uint32_t object_label) {
  require(finite(x0_m) && finite(y0_m) && finite(x1_m) && finite(y1_m),
          "wall: end points must be finite");
  const double length = std::hypot(x1_m - x0_m, y1_m - y0_m);
  require(length > 0.0, "wall: end points must differ");
  require(finite(height_m) && height_m > 0.f, "wall: height_m must be > 0");
  require(finite(thickness_m) && thickness_m > 0.f, "wall: thickness_m must be > 0");
  const double yaw = std::atan2(y1_m - y0_m, x1_m - x0_m) / kDegToRad;
  return box(0.5f * (x0_m + x1_m), 0.5f * (y0_m + y1_m), static_cast<float>(length), thickness_m,
             height_m, static_cast<float>(yaw), object_label);
}

Scene& Scene::pole(float cx_m, float cy_m, float radius_m, float height_m) {
  require(finite(cx_m) && finite(cy_m), "pole: centre must be finite");
  require(finite(radius_m) && radius_m > 0.f, "pole: radius_m must be > 0");
  require(finite(height_m) && height_m > 0.f, "pole: height_m must be > 0");
  detail::Primitive p;
  p.kind = detail::Primitive::Kind::kCylinder;
  p.cx = cx_m;
  p.cy = cy_m;
  p.hx = radius_m;
  p.hy = footprint_base(cx_m, cy_m, radius_m);
  p.hz = height_at(cx_m, cy_m) + height_m;
  p.cz = 0.5 * (p.hy + p.hz);
  p.label = label::kPole;
  primitives_.push_back(p);
  return *this;
}

Scene& Scene::tree(float cx_m, float cy_m, float trunk_radius_m, float trunk_height_m,
                   float canopy_radius_m) {
  require(finite(trunk_height_m) && trunk_height_m > 0.f, "tree: trunk_height_m must be > 0");
  require(finite(canopy_radius_m) && canopy_radius_m > 0.f, "tree: canopy_radius_m must be > 0");
  const double g = height_at(cx_m, cy_m);
  const double rz = 0.8 * canopy_radius_m;
  pole(cx_m, cy_m, trunk_radius_m, trunk_height_m + static_cast<float>(0.5 * rz));
  primitives_.back().label = label::kTrunk;
  detail::Primitive c;
  c.kind = detail::Primitive::Kind::kEllipsoid;
  c.cx = cx_m;
  c.cy = cy_m;
  c.cz = g + trunk_height_m + rz;
  c.hx = c.hy = canopy_radius_m;
  c.hz = rz;
  c.label = label::kVegetation;
  c.transmission = 0.3f;
  primitives_.push_back(c);
  return *this;
}

Scene& Scene::bush(float cx_m, float cy_m, float radius_m) {
  require(finite(cx_m) && finite(cy_m), "bush: centre must be finite");
  require(finite(radius_m) && radius_m > 0.f, "bush: radius_m must be > 0");
  detail::Primitive c;
  c.kind = detail::Primitive::Kind::kEllipsoid;
  c.cx = cx_m;
  c.cy = cy_m;
  c.hx = c.hy = radius_m;
  c.hz = 0.7 * radius_m;
  c.cz = height_at(cx_m, cy_m) + 0.8 * c.hz;  // sunk a little: no gap under the foliage
  c.label = label::kVegetation;
  c.transmission = 0.2f;
  primitives_.push_back(c);
  return *this;
}

Scene& Scene::person(float cx_m, float cy_m, float yaw_deg) {
  return box(cx_m, cy_m, 0.35f, 0.5f, 1.75f, yaw_deg, label::kPerson);
}

Scene& Scene::car(float cx_m, float cy_m, float yaw_deg) {
  require(finite(cx_m) && finite(cy_m) && finite(yaw_deg), "car: centre and yaw must be finite");
  const double yaw = yaw_deg * kDegToRad, c = std::cos(yaw), s = std::sin(yaw);
  const double g = height_at(cx_m, cy_m);
  const double base = footprint_base(cx_m, cy_m, 2.4);
  auto at = [&](double lx, double ly, double z0, double z1, double len, double wid) {
    add_box(cx_m + lx * c - ly * s, cy_m + lx * s + ly * c, z0, z1, len, wid, yaw, label::kCar);
  };
  at(0.0, 0.0, g + 0.25, g + 1.0, 4.5, 1.8);  // body
  at(-0.3, 0.0, g + 1.0, g + 1.5, 2.4, 1.6);  // cabin
  for (double lx : {-1.45, 1.4})
    for (double ly : {-0.75, 0.75}) at(lx, ly, base, g + 0.65, 0.65, 0.25);  // wheels
  return *this;
}

Scene& Scene::truck(float cx_m, float cy_m, float yaw_deg) {
  require(finite(cx_m) && finite(cy_m) && finite(yaw_deg), "truck: centre and yaw must be finite");
  const double yaw = yaw_deg * kDegToRad, c = std::cos(yaw), s = std::sin(yaw);
  const double g = height_at(cx_m, cy_m);
  const double base = footprint_base(cx_m, cy_m, 4.8);
  auto at = [&](double lx, double ly, double z0, double z1, double len, double wid) {
    add_box(cx_m + lx * c - ly * s, cy_m + lx * s + ly * c, z0, z1, len, wid, yaw, label::kTruck);
  };
  at(-1.25, 0.0, g + 1.0, g + 3.5, 7.0, 2.5);  // cargo box
  at(3.5, 0.0, g + 0.6, g + 3.0, 2.3, 2.4);    // cab
  for (double lx : {-3.6, -2.5, 3.6})
    for (double ly : {-1.0, 1.0}) at(lx, ly, base, g + 1.0, 1.0, 0.4);  // wheels
  return *this;
}

Scene& Scene::ego_vehicle(float length_m, float width_m, float height_m) {
  box(0.f, 0.f, length_m, width_m, height_m, 0.f, label::kCar);
  primitives_.back().returns = false;
  return *this;
}

}  // namespace plane_ground::sim
