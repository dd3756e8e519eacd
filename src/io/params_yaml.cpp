#include <plane_ground/io/params_yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace plane_ground::io {

namespace {

// Shortest decimal that reads back as exactly `v` (so print-config -> config is the identity), but
// never more than the 9 digits that always suffice for a float.
std::string format_float(float v) {
  char buffer[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, static_cast<double>(v));
    if (std::strtof(buffer, nullptr) == v) break;
  }
  std::string s = buffer;
  // YAML reads "2" as an int: harmless for our reader, but a float looks like a float to a human.
  if (std::isfinite(v) && s.find_first_of(".eE") == std::string::npos) s += ".0";
  if (std::isnan(v)) s = ".nan";
  if (std::isinf(v)) s = v > 0 ? ".inf" : "-.inf";
  return s;
}

// The sensor pose's fields, for both directions (a nested mapping under sensor_pose).
template <typename V>
void visit_pose(V& v, SensorPose& pose) {
  v.field("x_m", pose.x_m, "m: the sensor's origin in the cloud's frame");
  v.field("y_m", pose.y_m, "m: the sensor's origin in the cloud's frame");
  v.field("z_m", pose.z_m, "m: e.g. 1.73 for a base_link cloud of a sensor 1.73 m up");
  v.field("roll_deg", pose.roll_deg, "deg: rotation about the cloud frame's x axis");
  v.field("pitch_deg", pose.pitch_deg, "deg: rotation about the cloud frame's y axis");
  v.field("yaw_deg", pose.yaw_deg,
          "deg: rotation about the cloud frame's z axis; R = Rz(yaw) Ry(pitch) Rx(roll)");
}

// ---------------------------------------------------------------------------------------------
// Writing: one "key: value  # comment" line per field, nested mappings indented by two spaces.
class Writer {
 public:
  explicit Writer(std::ostringstream& out, int indent = 0) : out_(out), indent_(indent) {}

  void field(const char* key, float& v, const char* comment) {
    line(key, format_float(v), comment);
  }
  void field(const char* key, std::uint32_t& v, const char* comment) {
    line(key, std::to_string(v), comment);
  }
  void field(const char* key, int& v, const char* comment) {
    line(key, std::to_string(v), comment);
  }
  void field(const char* key, bool& v, const char* comment) {
    line(key, v ? "true" : "false", comment);
  }
  void field(const char* key, MountEstimation& v, const char* comment) {
    line(key, to_string(v), comment);
  }
  void field(const char* key, SensorPose& pose, const char* comment) {
    out_ << pad() << key << ":  # " << comment << '\n';
    Writer nested(out_, indent_ + 2);
    visit_pose(nested, pose);
  }
  void field(const char* key, AreaLayout& layout, const char* comment) {
    out_ << pad() << key << ":  # " << comment << '\n';
    Writer nested(out_, indent_ + 2);
    nested.field("min_range_m", layout.min_range_m,
                 "m: inner edge of the first zone; nearer points are the ego vehicle or use the "
                 "first ring's plane");
    out_ << pad()
         << "  zones:  # from the sensor outwards: outer_radius_m (m), rings (count), "
            "sectors (count per ring)\n";
    for (Zone& z : layout.zones)
      out_ << pad() << "    - {outer_radius_m: " << format_float(z.outer_radius_m)
           << ", rings: " << z.rings << ", sectors: " << z.sectors << "}\n";
  }

 private:
  void line(const char* key, const std::string& value, const char* comment) {
    out_ << pad() << key << ": " << value << "  # " << comment << '\n';
  }
  std::string pad() const { return std::string(static_cast<std::size_t>(indent_), ' '); }
  std::ostringstream& out_;
  int indent_;
};

// ---------------------------------------------------------------------------------------------
// Reading: looks up each known key, converts strictly, then rejects every key it did not know.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string source, std::string prefix)
      : node_(node), source_(std::move(source)), prefix_(std::move(prefix)) {}

  void field(const char* key, float& v, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    const std::string s = scalar(n, key, "a number");
    // YAML spells infinity and NaN .inf / .nan; accept them so validate() can name the field.
    if (s == ".inf" || s == "+.inf" || s == ".Inf") {
      v = std::numeric_limits<float>::infinity();
      return;
    }
    if (s == "-.inf" || s == "-.Inf") {
      v = -std::numeric_limits<float>::infinity();
      return;
    }
    if (s == ".nan" || s == ".NaN") {
      v = std::numeric_limits<float>::quiet_NaN();
      return;
    }
    char* end = nullptr;
    errno = 0;
    const float parsed = std::strtof(s.c_str(), &end);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE) fail(key, n, "expected a number", s);
    v = parsed;
  }
  void field(const char* key, std::uint32_t& v, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    const long long parsed = integer(n, key, "a non-negative integer");
    if (parsed < 0 || parsed > static_cast<long long>(std::numeric_limits<std::uint32_t>::max()))
      fail(key, n, "expected an integer in [0, 4294967295]", n.Scalar());
    v = static_cast<std::uint32_t>(parsed);
  }
  void field(const char* key, int& v, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    const long long parsed = integer(n, key, "an integer");
    if (parsed < std::numeric_limits<int>::min() || parsed > std::numeric_limits<int>::max())
      fail(key, n, "integer out of range", n.Scalar());
    v = static_cast<int>(parsed);
  }
  void field(const char* key, bool& v, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    const std::string s = scalar(n, key, "true or false");
    if (s == "true" || s == "True" || s == "TRUE") {
      v = true;
    } else if (s == "false" || s == "False" || s == "FALSE") {
      v = false;
    } else {
      fail(key, n, "expected true or false", s);
    }
  }
  void field(const char* key, MountEstimation& v, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    const std::string s = scalar(n, key, "estimate or fixed");
    try {
      v = parse_mount_estimation(s);
    } catch (const std::invalid_argument&) {
      fail(key, n, "expected estimate or fixed", s);
    }
  }
  void field(const char* key, SensorPose& pose, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsMap())
      fail(key, n, "expected a mapping (x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg)", "");
    Reader nested(n, source_, path(key) + ".");
    visit_pose(nested, pose);
    nested.reject_unknown();
  }
  void field(const char* key, AreaLayout& layout, const char*) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsMap()) fail(key, n, "expected a mapping (min_range_m, zones)", "");
    Reader nested(n, source_, path(key) + ".");
    nested.field("min_range_m", layout.min_range_m, "");
    if (const YAML::Node zones = nested.take("zones")) {
      const std::string zones_path = path(key) + ".zones";
      if (!zones.IsSequence())
        throw std::invalid_argument(where(zones) + "key '" + zones_path +
                                    "': expected a list of {outer_radius_m, rings, sectors}");
      std::vector<Zone> parsed;
      for (std::size_t i = 0; i < zones.size(); ++i) {
        const std::string zone_path = zones_path + "[" + std::to_string(i) + "]";
        const YAML::Node z = zones[i];
        if (!z.IsMap())
          throw std::invalid_argument(where(z) + "key '" + zone_path +
                                      "': expected a mapping {outer_radius_m, rings, sectors}");
        Zone zone;
        Reader zone_reader(z, source_, zone_path + ".");
        for (const char* required : {"outer_radius_m", "rings", "sectors"})
          if (!z[required])
            throw std::invalid_argument(where(z) + "key '" + zone_path + "." + required +
                                        "' is missing (a zone needs all three fields)");
        zone_reader.field("outer_radius_m", zone.outer_radius_m, "");
        zone_reader.field("rings", zone.rings, "");
        zone_reader.field("sectors", zone.sectors, "");
        zone_reader.reject_unknown();
        parsed.push_back(zone);
      }
      layout.zones = parsed;
    }
    nested.reject_unknown();
  }

  void reject_unknown() const {
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!known_.count(key)) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw std::invalid_argument(where(entry.first) + "unknown key '" + prefix_ + key +
                                    "' (known here: " + list + ")");
      }
    }
  }

 private:
  YAML::Node take(const char* key) {
    known_.insert(key);
    const YAML::Node n = node_[key];
    if (n && n.IsNull()) fail(key, n, "has no value", "");
    return n;
  }
  std::string scalar(const YAML::Node& n, const char* key, const char* expected) const {
    if (!n.IsScalar())
      fail(key, n, std::string("expected ") + expected + ", got a list or mapping", "");
    return n.Scalar();
  }
  long long integer(const YAML::Node& n, const char* key, const char* expected) const {
    const std::string s = scalar(n, key, expected);
    char* end = nullptr;
    errno = 0;
    const long long parsed = std::strtoll(s.c_str(), &end, 10);
    if (end == s.c_str() || *end != '\0' || errno == ERANGE)
      fail(key, n, std::string("expected ") + expected, s);
    return parsed;
  }
  std::string path(const char* key) const { return prefix_ + key; }
  std::string where(const YAML::Node& n) const {
    const YAML::Mark mark = n.Mark();
    return source_ + (mark.line >= 0 ? ":" + std::to_string(mark.line + 1) : std::string()) + ": ";
  }
  [[noreturn]] void fail(const char* key, const YAML::Node& n, const std::string& problem,
                         const std::string& value) const {
    throw std::invalid_argument(where(n) + "key '" + path(key) + "': " + problem +
                                (value.empty() ? std::string() : ", got '" + value + "'"));
  }

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> known_;
};

// ---------------------------------------------------------------------------------------------
// The fields of each struct, once, for both directions. Comments: unit first, then why it matters.
template <typename V>
void visit(V& v, PlaneFitParams& p) {
  v.field("sensor_height_m", p.sensor_height_m,
          "m: height of the sensor's origin above the ground under it (the first ring's prior); "
          "any finite value, 0 or negative for a base_link or map frame");
  v.field("sensor_pose", p.sensor_pose,
          "the sensor's pose in the cloud's frame, p_cloud = R p_sensor + t (identity: the "
          "cloud is in the sensor frame)");
  v.field("mount_estimation", p.mount_estimation,
          "estimate (the scan's ground height and tilt win where they contradict sensor_height_m "
          "and the pose) or fixed (those are taken as true; the estimate only warns)");
  v.field("mount_height_tolerance_m", p.mount_height_tolerance_m,
          "m: an estimated ground height further than this from sensor_height_m contradicts it");
  v.field(
      "mount_level_tilt_deg", p.mount_level_tilt_deg,
      "deg: an estimated ground tilt beyond this is levelled (points rotated about the sensor)");
  v.field("layout", p.layout, "area division (step 1)");
  v.field("enable_area_division", p.enable_area_division,
          "bool: false = one area over the whole range (ablation)");
  v.field("enable_fitting_point_screening", p.enable_fitting_point_screening,
          "bool: false = every point of an area is a fitting point (ablation)");
  v.field("enable_normal_screening", p.enable_normal_screening,
          "bool: false = accept any plane, walls included (ablation)");
  v.field("lowest_point_count", p.lowest_point_count,
          "points: averaged for an area's lowest-point height (step 2)");
  v.field("seed_height_margin_m", p.seed_height_margin_m,
          "m: fitting points start at most this far above that height");
  v.field("prediction_margin_m", p.prediction_margin_m,
          "m: and at most this far from the nearer area's plane");
  v.field("reflection_depth_m", p.reflection_depth_m,
          "m: points deeper than this below the predicted ground are reflections");
  v.field("enable_lower_ground", p.enable_lower_ground,
          "bool: an area with no fitting points near the prediction may fit a level plane to the "
          "points deeper than reflection_depth_m (a ditch's floor) where most lie on it");
  v.field("min_fit_points", p.min_fit_points,
          "points: fewer screened points fit no plane of the area's own (>= 3)");
  v.field("min_height_fit_points", p.min_height_fit_points,
          "points: with fewer than min_fit_points, this many near the lowest still set the "
          "area's height under the neighbour's normal (1 to min_fit_points = off)");
  v.field("min_fit_spread_m", p.min_fit_spread_m,
          "m: fitting points spread less than this across their line keep the prior's normal");
  v.field("fit_iterations", p.fit_iterations,
          "count: refits to the points within the distance threshold (step 3, 1-100)");
  v.field("max_normal_angle_deg", p.max_normal_angle_deg,
          "deg: largest angle between a ground normal and the reference normal (step 4)");
  v.field("estimate_reference_normal", p.estimate_reference_normal,
          "bool: reference normal from the nearest ring's ground (tilted mounts) not the z axis");
  v.field("max_height_step_m", p.max_height_step_m,
          "m: largest jump of a plane from its neighbour's prediction (a curb is ~0.15 m)");
  v.field("distance_threshold_m", p.distance_threshold_m,
          "m: a point is ground within this height above its area's plane (step 5)");
  v.field("max_depth_below_m", p.max_depth_below_m,
          "m: points further below the plane are not ground (reflections)");
  v.field("enable_column_check", p.enable_column_check,
          "bool: a candidate is not ground when a non-ground return of its thin polar column is "
          "close above");
  v.field("column_azimuth_deg", p.column_azimuth_deg, "deg: column width in azimuth");
  v.field("column_radial_m", p.column_radial_m, "m: column depth in range");
  v.field("column_gap_m", p.column_gap_m,
          "m: a surface rising from the candidate leaves a smaller gap to the next return above");
  v.field("column_gap_beams", p.column_gap_beams,
          "beams: far away, the allowed gap is this many beam spacings at the range");
  v.field("beam_spacing_deg", p.beam_spacing_deg,
          "deg: vertical spacing of the sensor's beams (0 = estimate it from each scan)");
  v.field("column_cap_m", p.column_cap_m,
          "m: returns higher than this above the plane do not count (canopies, signs)");
  v.field("sparse_foot_reach_m", p.sparse_foot_reach_m,
          "m: on a sparse scan, a candidate at its column's lowest level with a return from "
          "column_gap_m to this far over it is a foot, not ground (0 = off)");
  v.field("sparse_surface_m", p.sparse_surface_m,
          "m: on a sparse scan, a candidate within this horizontally of a surface over it is a "
          "foot, not ground: feet by distance instead of by columns (0 = off)");
  v.field("enable_slope_following", p.enable_slope_following,
          "bool: follow ground rising or falling steadily from its area's plane (banks, ditches)");
  v.field("max_slope_deg", p.max_slope_deg, "deg: steepest slope followed (0-80)");
  v.field(
      "classify_out_of_range", p.classify_out_of_range,
      "bool: classify points outside [min_range, max_range] with the first / last ring's plane");
  v.field("num_threads", p.num_threads,
          "threads: OpenMP threads (0 = all cores); same output for any");
}

template <typename V>
void visit(V& v, RansacParams& p) {
  v.field("sensor_height_m", p.sensor_height_m,
          "m: sensor height above the ground; rejects planes far from the expected ground");
  v.field("distance_threshold_m", p.distance_threshold_m,
          "m: inlier distance = ground classification distance");
  v.field("max_angle_deg", p.max_angle_deg,
          "deg: largest angle of the plane normal from the sensor's z axis");
  v.field("max_iterations", p.max_iterations, "count: RANSAC iterations");
  v.field("num_threads", p.num_threads,
          "threads: classification pass only (0 = all cores); same output for any");
}

template <typename V>
void visit(V& v, GpfParams& p) {
  v.field("sensor_height_m", p.sensor_height_m,
          "m: sensor height above the ground; reflection rejection");
  v.field("lowest_point_count", p.lowest_point_count,
          "points: averaged for the lowest-point representative (LPR)");
  v.field("seed_height_margin_m", p.seed_height_margin_m,
          "m: seeds are the points below LPR + this");
  v.field("distance_threshold_m", p.distance_threshold_m,
          "m: ground = points within this of the plane");
  v.field("iterations", p.iterations, "count: plane fits per region (seeds, then refits), >= 1");
  v.field("segments_along_x", p.segments_along_x,
          "count: GPF's segments along x (the original paper used 3); unused by R-GPF");
  v.field("regionwise", p.regionwise, "bool: true = R-GPF, GPF per area of layout");
  v.field("layout", p.layout, "areas for R-GPF");
  v.field("num_threads", p.num_threads, "threads: OpenMP threads over regions (0 = all cores)");
}

template <typename Params>
std::string write(Params params, const char* header) {
  std::ostringstream out;
  out << "# " << header
      << "\n# Every field is optional in a --config file; absent ones keep "
         "their defaults.\n";
  Writer writer(out);
  visit(writer, params);
  return out.str();
}

template <typename Params>
void read(const std::string& text, Params& params, const std::string& source, const char* type) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ":" + std::to_string(e.mark.line + 1) +
                                ": not valid YAML (" + e.msg + ")");
  }
  Params parsed = params;  // unchanged on error
  if (root.IsNull()) {
    // An empty file sets nothing.
  } else if (!root.IsMap()) {
    throw std::invalid_argument(source + ": expected a mapping of " + type +
                                " fields at the top level");
  } else {
    Reader reader(root, source, "");
    visit(reader, parsed);
    reader.reject_unknown();
  }
  try {
    parsed.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  params = parsed;
}

}  // namespace

std::string to_yaml(const PlaneFitParams& params) {
  return write(
      params,
      "PlaneFitParams (method planefit): lengths in metres, angles in degrees, sensor frame "
      "(z up)");
}
void from_yaml(const std::string& yaml_text, PlaneFitParams& params, const std::string& source) {
  read(yaml_text, params, source, "PlaneFitParams");
}

std::string to_yaml(const RansacParams& params) {
  return write(params,
               "RansacParams (method ransac): lengths in metres, angles in degrees, sensor frame "
               "(z up)");
}
void from_yaml(const std::string& yaml_text, RansacParams& params, const std::string& source) {
  read(yaml_text, params, source, "RansacParams");
}

std::string to_yaml(const GpfParams& params) {
  return write(params, "GpfParams (methods gpf, rgpf): lengths in metres, sensor frame (z up)");
}
void from_yaml(const std::string& yaml_text, GpfParams& params, const std::string& source) {
  read(yaml_text, params, source, "GpfParams");
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": is a directory, not a file");
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return out.str();
}

}  // namespace plane_ground::io
