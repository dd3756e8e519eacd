#include <plane_ground/eval/perturb.h>

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace plane_ground::eval {

namespace {
Perturbation told(const char* name, float offset_m) {
  Perturbation p;
  p.name = name;
  p.told_height_offset_m = offset_m;
  return p;
}
Perturbation rotated(const char* name, float roll, float pitch, float yaw) {
  Perturbation p;
  p.name = name;
  p.roll_deg = roll, p.pitch_deg = pitch, p.yaw_deg = yaw;
  return p;
}
std::vector<Perturbation> make_suite() {
  std::vector<Perturbation> s;
  s.push_back(told("none", 0.f));
  s.push_back(told("height-1.0", -1.0f));
  s.push_back(told("height-0.5", -0.5f));
  s.push_back(told("height+0.5", 0.5f));
  s.push_back(told("height+0.8", 0.8f));
  s.push_back(told("height+1.5", 1.5f));
  Perturbation vehicle;
  vehicle.name = "vehicle_frame";
  vehicle.shift_heights = 1.f;
  s.push_back(vehicle);
  Perturbation raised;
  raised.name = "origin_raised_0.8";
  raised.shift_m = -0.8f;
  s.push_back(raised);
  s.push_back(rotated("pitch-10", 0.f, -10.f, 0.f));
  for (const int deg : {3, 6, 10, 15, 20, 30})
    s.push_back(
        rotated(("pitch" + std::to_string(deg)).c_str(), 0.f, static_cast<float>(deg), 0.f));
  for (const int deg : {5, 10, 20})
    s.push_back(rotated(("roll" + std::to_string(deg)).c_str(), static_cast<float>(deg), 0.f, 0.f));
  s.push_back(rotated("yaw90", 0.f, 0.f, 90.f));
  Perturbation flipped;
  flipped.name = "upside_down";
  flipped.upside_down = true;
  s.push_back(flipped);
  for (const int percent : {50, 90}) {
    Perturbation drop;
    drop.name = "drop" + std::to_string(percent);
    drop.drop_fraction = static_cast<float>(percent) / 100.f;
    s.push_back(drop);
  }
  return s;
}
}  // namespace

const std::vector<Perturbation>& standard_perturbations() {
  static const std::vector<Perturbation> suite = make_suite();
  return suite;
}

const Perturbation& find_perturbation(const std::string& name) {
  for (const Perturbation& p : standard_perturbations())
    if (p.name == name) return p;
  std::string known;
  for (const Perturbation& p : standard_perturbations())
    known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown perturbation '" + name + "' (known: " + known + ")");
}

bool keeps_point(std::uint64_t index, float drop_fraction) {
  std::uint64_t z = index + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const double u = static_cast<double>(z >> 11) * 0x1.0p-53;
  return u >= static_cast<double>(drop_fraction);
}

void apply_perturbation(const Perturbation& p, float nominal_height_m, std::size_t stride,
                        std::vector<float>& points, std::vector<std::uint32_t>& labels) {
  if (stride < 3) throw std::invalid_argument("apply_perturbation: stride must be >= 3");
  if (points.size() % stride != 0)
    throw std::invalid_argument("apply_perturbation: point buffer is not a whole number of points");
  const std::size_t n = points.size() / stride;
  if (!labels.empty() && labels.size() != n)
    throw std::invalid_argument("apply_perturbation: " + std::to_string(labels.size()) +
                                " labels for " + std::to_string(n) + " points");
  constexpr double kDeg = M_PI / 180.0;
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(p.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(p.pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(p.roll_deg * kDeg, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const double shift = static_cast<double>(p.shift_heights) * nominal_height_m + p.shift_m;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.drop_fraction > 0.f && !keeps_point(i, p.drop_fraction)) continue;
    float* in = &points[i * stride];
    float* out = &points[kept * stride];
    Eigen::Vector3d q = rotation * Eigen::Vector3d(in[0], in[1], in[2]);
    if (p.upside_down) q = Eigen::Vector3d(q.x(), -q.y(), -q.z());
    q.z() += shift;
    for (std::size_t k = 3; k < stride; ++k) out[k] = in[k];
    out[0] = static_cast<float>(q.x()), out[1] = static_cast<float>(q.y()),
    out[2] = static_cast<float>(q.z());
    if (!labels.empty()) labels[kept] = labels[i];
    ++kept;
  }
  points.resize(kept * stride);
  if (!labels.empty()) labels.resize(kept);
}

}  // namespace plane_ground::eval
