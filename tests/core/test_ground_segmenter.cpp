// segment_ground (the method, docs/ARCHITECTURE.md steps 1-5) on simulated scenes with exact
// labels: each ablation switch is shown to matter (on vs off on the scene it exists for), thread
// count and Workspace reuse do not change the output, bad input gives a defined result or a clear
// error.
//
// The defaults are still being tuned: floors sit well below the figures seen (printed by each
// test), and the ablation tests assert relations between on and off rather than exact numbers.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/eval/metrics.h>
#include <plane_ground/ground_segmenter.h>
#include <plane_ground/sim/simulator.h>

#include "core/area_fit.h"       // detail::fit_area
#include "core/classify.h"       // detail::points_clear_of_feet
#include "core/kernels/cpu.h"    // detail::use_avx2_kernels
#include "core/surface_feet.h"   // detail::unfoot_by_surfaces
#include "core/working_frame.h"  // detail::azimuth_return_spacing_deg
#include "test_helpers.h"

// ---- a counting allocator: every heap allocation of this test binary goes through here ----------
// ThreadSanitizer's runtime defines operator new itself (a second definition does not link), so
// under TSan the allocation count is not taken and the steady-state check is skipped.
#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define PLANE_GROUND_TEST_UNDER_TSAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define PLANE_GROUND_TEST_UNDER_TSAN 1
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
#ifdef PLANE_GROUND_TEST_UNDER_TSAN
constexpr bool kCountsAllocations = false;
#else
constexpr bool kCountsAllocations = true;
#endif
}  // namespace

#ifndef PLANE_GROUND_TEST_UNDER_TSAN
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace plane_ground {
namespace {

namespace label = sim::label;
constexpr std::uint64_t kSeed = 17;

PointView view_of(const sim::Scan& scan) {
  return PointView::packed(scan.xyz.data(), scan.size());
}

sim::Scan simulate_hdl64(const sim::Scene& scene, std::uint64_t seed = kSeed) {
  return sim::simulate(scene, sim::sensor_model("hdl64"), sim::Mount{}, seed);
}

eval::Confusion score(const sim::Scan& scan, const std::vector<std::uint8_t>& ground,
                      float sensor_height_m = 1.73f) {
  return eval::score_frame(view_of(scan), ground, scan.labels, eval::LabelPreset::kSemanticKitti,
                           eval::EvaluationRule::kPatchworkPlusPlus, sensor_height_m);
}

// Fraction of the points that `keep(i)` selects that were called ground; -1 if none selected.
template <typename Keep>
double ground_fraction(const sim::Scan& scan, const std::vector<std::uint8_t>& ground, Keep keep) {
  std::size_t selected = 0, called = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!keep(i)) continue;
    ++selected;
    called += ground[i] != 0;
  }
  return selected ? static_cast<double>(called) / static_cast<double>(selected) : -1.0;
}

double fraction_of_label(const sim::Scan& scan, const std::vector<std::uint8_t>& ground,
                         std::uint32_t which) {
  return ground_fraction(scan, ground, [&](std::size_t i) { return scan.labels[i] == which; });
}

double range_of(const sim::Scan& scan, std::size_t i) {
  return std::hypot(scan.xyz[3 * i], scan.xyz[3 * i + 1]);
}

void print_scores(const char* name, const eval::Confusion& c) {
  std::printf("  %-28s P %.4f R %.4f F1 %.4f\n", name, c.precision(), c.recall(), c.f1());
}

// ---- determinism
// ---------------------------------------------------------------------------------

void expect_identical(const SegmentationResult& a, const SegmentationResult& b, const char* what) {
  ASSERT_EQ(a.ground.size(), b.ground.size()) << what;
  EXPECT_TRUE(a.ground == b.ground) << what << ": labels differ";
  ASSERT_EQ(a.planes.size(), b.planes.size()) << what;
  for (std::size_t k = 0; k < a.planes.size(); ++k) {
    const Plane &p = a.planes[k], &q = b.planes[k];
    // Bitwise: the same arithmetic in the same order, whatever the thread count.
    EXPECT_TRUE(p.status == q.status && p.normal == q.normal && p.d == q.d &&
                p.fit_point_count == q.fit_point_count && p.area_point_count == q.area_point_count)
        << what << ": plane of area " << k << " differs";
  }
  EXPECT_EQ(a.reference_normal, b.reference_normal) << what;
  EXPECT_EQ(a.non_finite_count, b.non_finite_count) << what;
}

TEST(GroundSegmenter, OutputIsIdenticalForAnyThreadCount) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), kSeed);
  ASSERT_GT(scan.size(), 100000u);  // a full-size scan, so every area and thread gets work
  PlaneFitParams params;
  params.num_threads = 1;
  const SegmentationResult one = segment_ground(view_of(scan), params);
  for (const int threads : {2, 8, 0}) {
    params.num_threads = threads;
    const SegmentationResult many = segment_ground(view_of(scan), params);
    expect_identical(one, many, ("num_threads " + std::to_string(threads)).c_str());
  }
  // With an index list too (the other entry-to-point path).
  std::vector<std::int32_t> indices;
  for (std::size_t i = 0; i < scan.size(); i += 2) indices.push_back(static_cast<std::int32_t>(i));
  params.num_threads = 1;
  const SegmentationResult sub1 =
      segment_ground(view_of(scan), IndexSpan{indices.data(), indices.size()}, params);
  params.num_threads = 8;
  const SegmentationResult sub8 =
      segment_ground(view_of(scan), IndexSpan{indices.data(), indices.size()}, params);
  expect_identical(sub1, sub8, "indices, 8 threads");
}

// The parallel paths that depend on the grids' shapes: an odd sector count keeps the fits ring by
// ring (no azimuth wedges), an odd number of column azimuth bins keeps the column scatter on one
// thread. Each must still give the one-thread result.
// The class that owns parameters, buffers and result gives what segment_ground() gives, scan after
// scan (its workspace reused across different scenes), with indices and with a pose; bad
// parameters are refused and leave the old ones.
TEST(GroundSegmenter, ClassGivesTheFreeFunctionsResultScanAfterScan) {
  PlaneFitParams params;
  params.num_threads = 2;
  GroundSegmenter segmenter(params);
  EXPECT_TRUE(segmenter.result().ground.empty());
  for (const char* name : {"urban_flat", "hills", "crowded", "urban_flat"}) {
    const sim::Scan scan = sim::simulate(sim::scenario(name), kSeed);
    expect_identical(segmenter.segment(view_of(scan)), segment_ground(view_of(scan), params), name);
    EXPECT_EQ(segmenter.grid().area_count(), segmenter.result().planes.size()) << name;
    std::vector<std::int32_t> every_other;
    for (std::size_t i = 0; i < scan.size(); i += 2)
      every_other.push_back(static_cast<std::int32_t>(i));
    const IndexSpan span{every_other.data(), every_other.size()};
    expect_identical(segmenter.segment(view_of(scan), span),
                     segment_ground(view_of(scan), span, params), name);
    SensorPose lifted;
    lifted.z_m = 0.5f;
    Workspace ws;
    SegmentationResult posed;
    segment_ground(view_of(scan), {}, params, lifted, ws, posed);
    expect_identical(segmenter.segment(view_of(scan), {}, lifted), posed, name);
  }
  PlaneFitParams bad = params;
  bad.distance_threshold_m = -1.f;
  EXPECT_THROW(segmenter.setParams(bad), std::invalid_argument);
  EXPECT_EQ(segmenter.params().distance_threshold_m, params.distance_threshold_m);
  EXPECT_THROW(GroundSegmenter{bad}, std::invalid_argument);
}

TEST(GroundSegmenter, OutputIsIdenticalForAnyThreadCountOnOddGrids) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), kSeed);
  for (const bool odd_sectors : {false, true}) {
    PlaneFitParams params;
    if (odd_sectors) params.layout.zones = {{20.f, 3, 15}, {80.f, 5, 33}};
    params.column_azimuth_deg = odd_sectors ? 0.5f : 0.7f;  // 720 bins (even) or 515 (odd)
    params.num_threads = 1;
    const SegmentationResult one = segment_ground(view_of(scan), params);
    for (const int threads : {2, 3}) {
      params.num_threads = threads;
      const SegmentationResult many = segment_ground(view_of(scan), params);
      expect_identical(one, many,
                       (std::string(odd_sectors ? "odd sectors, " : "odd column bins, ") +
                        std::to_string(threads) + " threads")
                           .c_str());
    }
  }
}

// The hand-written AVX2 kernels (src/core/kernels/) against the portable code, on every
// simulated scenario: the same labels and planes, bit for bit. (The compiler's AVX2 copies of the
// loops, target_clones, cannot be switched off at run time; they were checked the same way against
// a build without them.)
TEST(GroundSegmenter, Avx2KernelsGiveThePortableCodesBits) {
  if (!detail::use_avx2_kernels(true)) GTEST_SKIP() << "this CPU (or build) has no AVX2 kernels";
  for (const std::string& name : sim::scenario_names()) {
    const sim::Scan scan = sim::simulate(sim::scenario(name), kSeed);
    for (const int threads : {1, 2}) {
      PlaneFitParams params;
      params.num_threads = threads;
      ASSERT_TRUE(detail::use_avx2_kernels(true));
      const SegmentationResult vector = segment_ground(view_of(scan), params);
      detail::use_avx2_kernels(false);
      const SegmentationResult portable = segment_ground(view_of(scan), params);
      expect_identical(vector, portable,
                       (name + ", " + std::to_string(threads) + " threads").c_str());
    }
  }
  detail::use_avx2_kernels(true);
}

// Points right on and one float step either side of every ring's edge (on the axes, where the
// range is exactly the coordinate) and all around at odd azimuths: each area holds the points
// AreaGrid::area_of() puts in it, with the AVX2 lookup and without, for the default layout,
// layouts of 16 rings (the most the AVX2 lookup takes) and fewer, around its groups of four ring
// edges, and one of 17 (the portable lookup).
TEST(GroundSegmenter, AreasHoldThePointsTheGridAssignsAtRingAndSectorEdges) {
  // 0: the default layout.
  for (const std::uint32_t rings : {0u, 1u, 4u, 5u, 8u, 9u, 12u, 13u, 16u, 17u}) {
    PlaneFitParams params;
    if (rings > 0) params.layout.zones = {{60.f, rings, 7}};
    const AreaGrid grid(params.effective_layout());
    std::vector<float> xyz;
    auto add = [&](float x, float y) { xyz.insert(xyz.end(), {x, y, -1.7f}); };
    std::vector<float> ranges = {0.f, 0.5f * grid.min_range_m(), 1.5f * grid.max_range_m()};
    for (const Ring& ring : grid.rings())
      for (const float edge : {ring.inner_radius_m, ring.outer_radius_m})
        for (const float r : {std::nextafter(edge, 0.f), edge, std::nextafter(edge, 1e9f)})
          ranges.push_back(r);
    for (const float r : ranges) {
      add(r, 0.f), add(0.f, r), add(-r, 0.f), add(0.f, -r);
      for (int k = 0; k < 211; ++k) {
        const float azimuth = static_cast<float>(k) * 0.0297f;
        add(r * std::cos(azimuth), r * std::sin(azimuth));
      }
    }
    const PointView view = PointView::packed(xyz.data(), xyz.size() / 3);
    std::vector<std::uint32_t> expected(grid.area_count(), 0);
    for (std::size_t i = 0; i < view.size(); ++i)
      ++expected[grid.area_of(xyz[3 * i], xyz[3 * i + 1])];
    for (const bool avx2 : {true, false}) {
      if (avx2 && !detail::use_avx2_kernels(true)) continue;
      detail::use_avx2_kernels(avx2);
      const SegmentationResult result = segment_ground(view, params);
      for (std::uint32_t area = 0; area < grid.area_count(); ++area)
        ASSERT_EQ(result.planes[area].area_point_count, expected[area])
            << "area " << area << " of " << grid.area_count() << (avx2 ? ", AVX2" : ", portable");
    }
    detail::use_avx2_kernels(true);
  }
}

TEST(GroundSegmenter, ReportsEachStepsTime) {
  const sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), kSeed);
  const SegmentationResult result = segment_ground(view_of(scan), PlaneFitParams{});
  const SegmentationResult::StepTimes& t = result.step_ms;
  for (const double ms : {t.areas_ms, t.sort_ms, t.beam_ms, t.prior_ms, t.fits_ms})
    EXPECT_TRUE(ms >= 0.0 && ms < 60'000.0) << ms;
  // A 100k-point scan takes measurable time in its per-point steps.
  EXPECT_GT(t.areas_ms + t.fits_ms, 0.0);
}

TEST(GroundSegmenter, WorkspaceReuseGivesIdenticalResultsAndStopsAllocating) {
  const sim::Scan a = sim::simulate(sim::scenario("urban_flat"), kSeed);
  const sim::Scan b = sim::simulate(sim::scenario("hills"), kSeed);
  PlaneFitParams params;
  const SegmentationResult fresh = segment_ground(view_of(a), params);

  Workspace ws;
  SegmentationResult result;
  segment_ground(view_of(a), {}, params, ws, result);
  expect_identical(fresh, result, "first call on a workspace");
  segment_ground(view_of(b), {}, params, ws, result);  // another scan in between
  EXPECT_NE(result.ground, fresh.ground);
  segment_ground(view_of(a), {}, params, ws, result);
  expect_identical(fresh, result, "after another scan");

  // Steady state (docs/ARCHITECTURE.md): the same scan again allocates nothing on the heap.
  const std::size_t before = g_allocations.load();
  segment_ground(view_of(a), {}, params, ws, result);
  const std::size_t allocations = g_allocations.load() - before;
  if (kCountsAllocations) {
    EXPECT_EQ(allocations, 0u) << "heap allocations in a steady-state call";
  }
  expect_identical(fresh, result, "steady state");

  // ... and so does a scan in another frame: a pose (the transform into the working frame) and
  // a tilt that is levelled (the beam spacing's search over axes).
  {
    sim::Scenario tilted = sim::scenario("urban_flat");
    tilted.mount.pitch_deg = 15.f;
    const sim::Scan c = sim::simulate(tilted, 11);
    PlaneFitParams posed = params;
    posed.sensor_pose.z_m = 1.f;
    posed.sensor_pose.yaw_deg = 20.f;
    Workspace other;
    SegmentationResult out;
    segment_ground(view_of(c), {}, posed, other, out);
    ASSERT_TRUE(out.diagnosis.levelled);
    const std::vector<std::uint8_t> first = out.ground;
    const std::size_t start = g_allocations.load();
    segment_ground(view_of(c), {}, posed, other, out);
    if (kCountsAllocations) {
      EXPECT_EQ(g_allocations.load() - start, 0u) << "heap allocations in a levelled, posed call";
    }
    EXPECT_EQ(out.ground, first);
  }

  // A changed layout is picked up (the grid is rebuilt, not reused stale).
  PlaneFitParams coarse = params;
  coarse.layout.zones = {{80.f, 8, 16}};
  segment_ground(view_of(a), {}, coarse, ws, result);
  EXPECT_EQ(result.planes.size(), 8u * 16);
  expect_identical(segment_ground(view_of(a), coarse), result, "after a layout change");
}

// ---- scenes
// --------------------------------------------------------------------------------------

TEST(GroundSegmenter, FlatGroundWithBoxes) {
  sim::Scene scene;
  scene.flat_ground(label::kRoad);
  for (int k = 0; k < 10; ++k) {
    const float a = 0.6f * static_cast<float>(k), r = 7.f + 3.5f * static_cast<float>(k);
    scene.box(r * std::cos(a), r * std::sin(a), 3.f, 2.f, 1.2f + 0.3f * static_cast<float>(k % 4),
              20.f * static_cast<float>(k), label::kBuilding);
  }
  const sim::Scan scan = simulate_hdl64(scene);
  const SegmentationResult result = segment_ground(view_of(scan), PlaneFitParams{});
  const eval::Confusion c = score(scan, result.ground);
  const double boxes = fraction_of_label(scan, result.ground, label::kBuilding);
  print_scores("flat + boxes", c);
  std::printf("  box points called ground %.4f\n", boxes);
  EXPECT_GT(c.recall(), 0.97);
  EXPECT_GT(c.precision(), 0.95);
  EXPECT_GT(c.f1(), 0.96);
  EXPECT_LT(boxes, 0.1);
  // The ground is found at the mount's height.
  EXPECT_NEAR(result.planes.front().height_at(5.f, 0.f), -1.73f, 0.05f);
}

TEST(GroundSegmenter, TenDegreeSlope) {
  sim::Scene scene;
  scene.flat_ground(label::kRoad).slope(10.f, 8.f, 0.f);  // rising ahead beyond x = 8 m
  scene.box(-12.f, 6.f, 4.f, 2.f, 1.5f, 0.f, label::kCar)
      .box(20.f, -5.f, 4.f, 2.f, 1.5f, 0.f, label::kCar);
  const sim::Scan scan = simulate_hdl64(scene);
  const SegmentationResult result = segment_ground(view_of(scan), PlaneFitParams{});
  const eval::Confusion c = score(scan, result.ground);
  const double on_slope = ground_fraction(scan, result.ground, [&](std::size_t i) {
    return scan.labels[i] == label::kRoad && scan.xyz[3 * i] > 12.f;
  });
  print_scores("10 deg slope", c);
  std::printf("  slope recall (x > 12 m) %.4f\n", on_slope);
  EXPECT_GT(on_slope, 0.9);
  EXPECT_GT(c.f1(), 0.93);
  // The single-plane ablation cannot follow the slope: it loses much of it.
  PlaneFitParams one_plane;
  one_plane.enable_area_division = false;
  const SegmentationResult single = segment_ground(view_of(scan), one_plane);
  const double single_slope = ground_fraction(scan, single.ground, [&](std::size_t i) {
    return scan.labels[i] == label::kRoad && scan.xyz[3 * i] > 12.f;
  });
  std::printf("  slope recall, one plane   %.4f\n", single_slope);
  EXPECT_LT(single_slope, on_slope - 0.2);
}

TEST(GroundSegmenter, WallBesideTheRoadNeedsNormalScreening) {
  sim::Scene scene;
  scene.flat_ground(label::kRoad);
  scene.wall(-50.f, 3.15f, 50.f, 3.15f, 3.f, 0.3f, label::kBuilding);  // face 3 m to the left
  scene.wall(-50.f, -8.f, 50.f, -8.f, 6.f, 0.3f, label::kBuilding);
  const sim::Scan scan = simulate_hdl64(scene);
  PlaneFitParams on, off;
  off.enable_normal_screening = false;
  const SegmentationResult with = segment_ground(view_of(scan), on);
  const SegmentationResult without = segment_ground(view_of(scan), off);
  const double wall_on = fraction_of_label(scan, with.ground, label::kBuilding);
  const double wall_off = fraction_of_label(scan, without.ground, label::kBuilding);
  const eval::Confusion c_on = score(scan, with.ground), c_off = score(scan, without.ground);
  print_scores("wall, normal screening on", c_on);
  print_scores("wall, normal screening off", c_off);
  std::printf("  wall points called ground: on %.4f off %.4f\n", wall_on, wall_off);
  EXPECT_LT(wall_on, 0.08);
  EXPECT_GT(c_on.f1(), 0.93);
  // Off, the wall's areas are fitted to the wall and much more of it becomes ground.
  EXPECT_GT(wall_off, wall_on + 0.05);
  EXPECT_GT(wall_off, 2 * wall_on);
  EXPECT_LT(c_off.precision(), c_on.precision());
  std::size_t rejected = 0;
  for (const Plane& p : with.planes) rejected += p.status == AreaStatus::kRejectedNormal;
  EXPECT_GT(rejected, 0u) << "no area was rejected for its normal";
}

TEST(GroundSegmenter, CloseWallScenario) {
  const sim::Scenario s = sim::scenario("wall_close");
  const sim::Scan scan = sim::simulate(s, kSeed);
  PlaneFitParams on, off;
  off.enable_normal_screening = false;
  const auto with = segment_ground(view_of(scan), on).ground;
  const auto without = segment_ground(view_of(scan), off).ground;
  const double wall_on = fraction_of_label(scan, with, label::kBuilding);
  const double wall_off = fraction_of_label(scan, without, label::kBuilding);
  print_scores("wall_close on", score(scan, with));
  print_scores("wall_close off", score(scan, without));
  std::printf("  building points called ground: on %.4f off %.4f\n", wall_on, wall_off);
  EXPECT_GT(score(scan, with).f1(), 0.9);
  EXPECT_GE(wall_off, wall_on);
}

TEST(GroundSegmenter, SidewalkBeyondA15cmCurbIsGround) {
  sim::Scene scene;
  scene.flat_ground(label::kRoad).curb(5.f, 0.15f).curb(-5.f, 0.15f);
  scene.box(0.f, 16.f, 60.f, 8.f, 9.f, 0.f, label::kBuilding);
  for (float x : {-15.f, 9.f}) scene.car(x, -3.5f, 0.f);
  const sim::Scan scan = simulate_hdl64(scene);
  const SegmentationResult result = segment_ground(view_of(scan), PlaneFitParams{});
  const eval::Confusion c = score(scan, result.ground);
  const double sidewalk = fraction_of_label(scan, result.ground, label::kSidewalk);
  const double road = fraction_of_label(scan, result.ground, label::kRoad);
  print_scores("15 cm curb", c);
  std::printf("  sidewalk recall %.4f road recall %.4f\n", sidewalk, road);
  EXPECT_GT(sidewalk, 0.9);
  EXPECT_GT(road, 0.95);
  EXPECT_GT(c.f1(), 0.93);
}

TEST(GroundSegmenter, CurbsScenario) {
  const sim::Scan scan = sim::simulate(sim::scenario("curbs"), kSeed);
  const auto ground = segment_ground(view_of(scan), PlaneFitParams{}).ground;
  const eval::Confusion c = score(scan, ground);
  print_scores("curbs scenario", c);
  std::printf("  sidewalk %.4f terrain %.4f other-ground %.4f\n",
              fraction_of_label(scan, ground, label::kSidewalk),
              fraction_of_label(scan, ground, label::kTerrain),
              fraction_of_label(scan, ground, label::kOtherGround));
  EXPECT_GT(c.f1(), 0.9);
  EXPECT_GT(fraction_of_label(scan, ground, label::kSidewalk), 0.85);
}

TEST(GroundSegmenter, SparseFarGroundIsFoundWithAreaDivision) {
  // A gently rolling parking lot seen by a 64-beam sensor firing only 400 times a turn: beyond 40 m
  // the few beams that reach the ground leave a dozen points or so per area.
  sim::Scene scene;
  scene.flat_ground(label::kParking).rolling_hills(0.4f, 80.f, 5);
  for (float x : {-20.f, 14.f, 30.f}) scene.car(x, 6.f, 90.f);
  sim::SensorModel sparse = sim::sensor_model("hdl64");
  sparse.azimuth_steps = 400;
  const sim::Scan scan = sim::simulate(scene, sparse, sim::Mount{}, kSeed);
  const auto ground = segment_ground(view_of(scan), PlaneFitParams{}).ground;
  auto far_ground = [&](std::size_t i) {
    return sim::is_ground_label(scan.labels[i]) && range_of(scan, i) > 40.0 &&
           range_of(scan, i) < 80.0;
  };
  std::size_t far_points = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) far_points += far_ground(i);
  const double far_recall = ground_fraction(scan, ground, far_ground);
  print_scores("sparse far ground", score(scan, ground));
  std::printf("  ground points beyond 40 m: %zu, recall %.4f\n", far_points, far_recall);
  EXPECT_GT(far_points, 300u);
  EXPECT_GT(far_recall, 0.8);
}

// The far_sparse scenario (ego vehicle and parked cars hide the near ground; ground mostly beyond
// 40 m; issue #15, item 3): the near rings hold mostly the cars' bumpers and sills, whose planes,
// 0.25-0.5 m above the ground, a height step of 0.5 m let through and passed outwards. With the
// step at 0.35 m they borrow the ground already found (in the first ring the mount estimate's)
// instead. Measured: F1 0.8418 against 0.6996 with the 0.5 m step (0.57 with the defaults of
// 2bef93a), recall beyond 40 m 0.58, car points called ground 0.013. Lower ground
// (enable_lower_ground) recovers some of what the 0.5 m step loses (0.7679 with it). Since the
// crowded first ring takes the scan's ground normal (below): F1 0.8961 against 0.8796, recall
// beyond 40 m 0.80, car points called ground 0.014.
TEST(GroundSegmenter, FarSparseScenario) {
  const sim::Scan scan = sim::simulate(sim::scenario("far_sparse"), kSeed);
  PlaneFitParams params, loose;
  loose.max_height_step_m = 0.5f;
  const auto ground = segment_ground(view_of(scan), params).ground;
  const auto ground_loose = segment_ground(view_of(scan), loose).ground;
  const double far_recall = ground_fraction(scan, ground, [&](std::size_t i) {
    return sim::is_ground_label(scan.labels[i]) && range_of(scan, i) > 40.0;
  });
  const double car_ground = fraction_of_label(scan, ground, label::kCar);
  print_scores("far_sparse", score(scan, ground));
  print_scores("far_sparse, 0.5 m step", score(scan, ground_loose));
  std::printf("  recall beyond 40 m %.4f, car points called ground %.4f\n", far_recall, car_ground);
  EXPECT_GT(score(scan, ground).f1(), 0.87);
  EXPECT_GT(score(scan, ground).f1(), score(scan, ground_loose).f1() + 0.01);
  EXPECT_GT(far_recall, 0.75);
  EXPECT_LT(car_ground, 0.02);
}

// Vehicles crowding the sensor leave the first ring a patch or two of ground (far_sparse: 3 % of
// its points); the plane through them tilted 0.86 degrees, and carried on outwards through the
// areas the cars hide it lay a metre under the ground 60 m out. The mount estimate, from the whole
// scan, finds the ground level (0.1 degrees): the prior takes its normal there. With the mount
// fixed (the estimate not used) the prior keeps its own fit, as before.
TEST(GroundSegmenter, ACrowdedFirstRingTakesTheScansGroundNormal) {
  const sim::Scan scan = sim::simulate(sim::scenario("far_sparse"), kSeed);
  PlaneFitParams estimated, fixed;
  fixed.mount_estimation = MountEstimation::kFixed;
  const SegmentationResult with = segment_ground(view_of(scan), estimated);
  const SegmentationResult without = segment_ground(view_of(scan), fixed);
  const float degree = static_cast<float>(M_PI) / 180.f;
  auto tilt = [&](const SegmentationResult& r) {
    return std::acos(std::clamp(r.reference_normal.z(), -1.f, 1.f)) / degree;
  };
  const double far_with = ground_fraction(scan, with.ground, [&](std::size_t i) {
    return sim::is_ground_label(scan.labels[i]) && range_of(scan, i) > 40.0;
  });
  const double far_without = ground_fraction(scan, without.ground, [&](std::size_t i) {
    return sim::is_ground_label(scan.labels[i]) && range_of(scan, i) > 40.0;
  });
  std::printf("  prior tilt %.2f deg (fixed mount: %.2f), recall beyond 40 m %.4f (%.4f)\n",
              tilt(with), tilt(without), far_with, far_without);
  EXPECT_LT(tilt(with), 0.3f);
  EXPECT_GT(tilt(without), 0.5f);
  EXPECT_GT(far_with, far_without + 0.05);
  EXPECT_GT(score(scan, with.ground).f1(), score(scan, without.ground).f1());
}

TEST(GroundSegmenter, OnePlaneLosesFarGroundOnAHill) {
  // Flat near the sensor, rising 6 degrees beyond 30 m (a hill ahead, ~5 m up at 80 m): every area
  // fits its own piece; one plane for the scan fits the near flat ground and loses the hill.
  sim::Scene scene;
  scene.flat_ground(label::kTerrain).slope(6.f, 30.f, 0.f);
  for (float x : {-12.f, 10.f, 25.f}) scene.car(x, -4.f, 0.f);
  const sim::Scan scan = simulate_hdl64(scene);
  PlaneFitParams on, off;
  off.enable_area_division = false;
  const SegmentationResult divided = segment_ground(view_of(scan), on);
  const SegmentationResult single = segment_ground(view_of(scan), off);
  EXPECT_EQ(single.planes.size(), 1u);
  auto far_hill = [&](std::size_t i) {
    return sim::is_ground_label(scan.labels[i]) && scan.xyz[3 * i] > 40.f;
  };
  const double far_on = ground_fraction(scan, divided.ground, far_hill);
  const double far_off = ground_fraction(scan, single.ground, far_hill);
  print_scores("hill, area division on", score(scan, divided.ground));
  print_scores("hill, area division off", score(scan, single.ground));
  std::printf("  hill recall beyond 40 m: on %.4f off %.4f\n", far_on, far_off);
  EXPECT_GT(far_on, 0.8);
  EXPECT_LT(far_off, far_on - 0.3);
}

TEST(GroundSegmenter, FittingPointScreeningKeepsRoofsAndBoxesOutOfThePlanes) {
  // Cars and boxes packed around the sensor: without screening, their points seed the areas' planes
  // and more of them are called ground.
  sim::Scene scene;
  scene.flat_ground(label::kRoad);
  for (int k = 0; k < 24; ++k) {
    const float a = 0.2618f * static_cast<float>(k), r = 6.f + 2.f * static_cast<float>(k % 5);
    scene.car(r * std::cos(a), r * std::sin(a), 15.f * static_cast<float>(k));
  }
  for (int k = 0; k < 12; ++k) {
    const float a = 0.5236f * static_cast<float>(k) + 0.2f,
                r = 20.f + 4.f * static_cast<float>(k % 3);
    scene.box(r * std::cos(a), r * std::sin(a), 4.f, 4.f, 1.6f, 0.f, label::kBuilding);
  }
  const sim::Scan scan = simulate_hdl64(scene);
  PlaneFitParams on, off;
  off.enable_fitting_point_screening = false;
  // The column check also removes object bases, whatever the planes, and slope following adds
  // ground beside them: both off in both runs, so the comparison isolates the fitting-point
  // screening.
  on.enable_column_check = off.enable_column_check = false;
  on.enable_slope_following = off.enable_slope_following = false;
  const auto with = segment_ground(view_of(scan), on).ground;
  const auto without = segment_ground(view_of(scan), off).ground;
  auto objects = [&](std::size_t i) {
    return scan.labels[i] == label::kCar || scan.labels[i] == label::kBuilding;
  };
  const double obj_on = ground_fraction(scan, with, objects);
  const double obj_off = ground_fraction(scan, without, objects);
  const eval::Confusion c_on = score(scan, with), c_off = score(scan, without);
  print_scores("objects, screening on", c_on);
  print_scores("objects, screening off", c_off);
  std::printf("  object points called ground: on %.4f off %.4f\n", obj_on, obj_off);
  EXPECT_GT(c_on.f1(), 0.9);
  // Off, object points seed the planes: more of them are called ground (0.038 against 0.020 when
  // measured), and the lifted or tilted planes lose ground too.
  EXPECT_GT(obj_off, 1.5 * obj_on);
  EXPECT_GT(c_on.f1(), c_off.f1() + 0.05);
}

// Slope following (issue #15, item 2) on the scenarios built for it: a bank rising 2 m beside the
// road from 10 to 30 m, a ditch falling 1.5 m from 8 to 16 m (HDL-32E), and a road cut whose 2.5 m
// retaining wall must stay non-ground. Measured with the defaults (F1 off -> on): embankment
// 98.97 -> 99.76, ditch 98.10 -> 99.67 (95.07 -> 97.12 without enable_lower_ground), road_cut 99.43
// -> 99.58 with the wall's points called ground unchanged; hills 97.18 -> 98.88, wall_close 99.30
// -> 99.48.
TEST(GroundSegmenter, SlopeFollowingFollowsBanksAndDitchesButNotWalls) {
  struct Case {
    const char* name;
    double floor_on, gain;  // F1 with following on, and its least gain over off
  };
  for (const Case& c :
       {Case{"embankment", 0.995, 0.004}, Case{"ditch", 0.965, 0.010}, Case{"road_cut", 0.985, 0.0},
        Case{"hills", 0.985, 0.003}, Case{"wall_close", 0.99, 0.0}}) {
    const sim::Scenario s = sim::scenario(c.name);
    const sim::Scan scan = sim::simulate(s, kSeed);
    PlaneFitParams on, off;
    on.sensor_height_m = off.sensor_height_m = s.mount.height_m;
    off.enable_slope_following = false;
    const auto with = segment_ground(view_of(scan), on).ground;
    const auto without = segment_ground(view_of(scan), off).ground;
    const eval::Confusion c_on = score(scan, with, s.mount.height_m);
    const eval::Confusion c_off = score(scan, without, s.mount.height_m);
    const double wall_on = fraction_of_label(scan, with, label::kBuilding);
    const double wall_off = fraction_of_label(scan, without, label::kBuilding);
    std::printf("%s\n", c.name);
    print_scores("  following on", c_on);
    print_scores("  following off", c_off);
    std::printf("  building points called ground: on %.4f off %.4f\n", wall_on, wall_off);
    EXPECT_GE(c_on.f1(), c.floor_on) << c.name;
    EXPECT_GE(c_on.f1(), c_off.f1() + c.gain) << c.name;
    // What following adds is ground: precision falls by at most 0.3 points (0.17 on embankment,
    // where the feet of the building across the road gain 0.04 % of its points).
    EXPECT_GE(c_on.precision(), c_off.precision() - 0.003) << c.name;
    // A wall is not a bank: following calls none of a retaining wall's or a close wall's points
    // ground that the planes did not (0.04 % more measured on road_cut).
    if (std::string(c.name) == "road_cut" || std::string(c.name) == "wall_close") {
      EXPECT_LE(wall_on, wall_off + 0.001) << c.name;
    }
  }
}

// Lower ground (enable_lower_ground): the ditch's floor, 1.5 m under the road beyond 16 m, is seen
// only beyond the slope down to it, which faces away from the sensor. The areas there hold no
// point within the reflection depth (1 m) of the road's plane, so they borrowed it, and their
// floor was called non-ground. Measured with the defaults (F1 off -> on): HDL-32E 97.12 -> 99.67,
// VLP-16 96.83 -> 99.03, VLP-32C 91.21 -> 98.60; with their presets (tests/core/test_presets.cpp)
// the VLP-16's 94.82 -> 99.44 and the VLP-32C's 84.70 -> 99.15.
TEST(GroundSegmenter, LowerGroundTakesTheDitchFloorBehindItsSlope) {
  for (const char* sensor : {"hdl32", "vlp16", "vlp32c"}) {
    sim::Scenario s = sim::scenario("ditch");
    s.sensor = sim::sensor_model(sensor);
    const sim::Scan scan = sim::simulate(s, kSeed);
    PlaneFitParams on, off;
    on.sensor_height_m = off.sensor_height_m = s.mount.height_m;
    off.enable_lower_ground = false;
    const eval::Confusion c_on =
        score(scan, segment_ground(view_of(scan), on).ground, s.mount.height_m);
    const eval::Confusion c_off =
        score(scan, segment_ground(view_of(scan), off).ground, s.mount.height_m);
    std::printf("ditch, %s\n", sensor);
    print_scores("  lower ground on", c_on);
    print_scores("  lower ground off", c_off);
    EXPECT_GE(c_on.f1(), 0.98) << sensor;
    EXPECT_GE(c_on.f1(), c_off.f1() + 0.02) << sensor;
    EXPECT_GE(c_on.precision(), c_off.precision() - 0.001) << sensor;
  }
}

// Reflections are not lower ground: where a sector's ground between 15 and 45 m gives only returns
// from under it (each ray carried on 1.1 to 3 m deeper, as the simulator's reflections are), the
// areas there have no fitting points near the prediction, and the deeper points are tried as lower
// ground. Scattered in depth, they give planes that hold less than half of them, or spread over
// the threshold's band, or (one beam's, on the cone of its rays) pass through the sensor: none is
// kept. Measured: 74 of the 2002 reflections are called ground with the rule as without it (slope
// following takes them for a falling slope); with only the "half of them" check, 532 were, and 486
// of the true ground points beyond were lost under the planes taken.
TEST(GroundSegmenter, ReflectionsUnderTheGroundAreNotLowerGround) {
  constexpr float kHeight = 1.8f, kPi = 3.14159265f;
  std::vector<float> xyz;
  std::vector<bool> reflected;
  std::uint64_t state = 12345;
  auto uniform = [&](float lo, float hi) {  // a small LCG: the same cloud on every platform
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<float>(state >> 40) / static_cast<float>(1ull << 24);
  };
  for (int beam = 0; beam < 40; ++beam) {
    const float elevation = (-25.f + 0.6f * static_cast<float>(beam)) * kPi / 180.f;  // to -1.6 deg
    const float ground_range = kHeight / std::tan(-elevation);
    for (int step = 0; step < 1800; ++step) {
      const float azimuth = static_cast<float>(step) * 0.2f * kPi / 180.f;
      const bool under =
          azimuth > 0.5f && azimuth < 1.5f && ground_range > 15.f && ground_range < 45.f;
      // Under the ground, the ray goes on to its reflection's depth.
      const float depth = under ? uniform(1.1f, 3.f) : 0.f;
      const float range = ground_range * (kHeight + depth) / kHeight;
      xyz.insert(xyz.end(),
                 {range * std::cos(azimuth), range * std::sin(azimuth), -kHeight - depth});
      reflected.push_back(under);
    }
  }
  PlaneFitParams on, off;
  on.sensor_height_m = off.sensor_height_m = kHeight;
  off.enable_lower_ground = false;
  const PointView view = PointView::packed(xyz.data(), xyz.size() / 3);
  const auto with = segment_ground(view, on).ground;
  const auto without = segment_ground(view, off).ground;
  std::size_t reflections = 0, ground = 0;
  std::size_t called[2] = {0, 0}, found[2] = {0, 0};  // with, without the rule
  for (std::size_t i = 0; i < reflected.size(); ++i) {
    (reflected[i] ? reflections : ground) += 1;
    (reflected[i] ? called : found)[0] += with[i];
    (reflected[i] ? called : found)[1] += without[i];
  }
  std::printf("  reflections called ground: %zu with lower ground, %zu without, of %zu\n",
              called[0], called[1], reflections);
  std::printf("  ground found: %zu with, %zu without, of %zu\n", found[0], found[1], ground);
  ASSERT_GT(reflections, 2000u);
  EXPECT_LE(called[0], called[1]);
  EXPECT_EQ(found[0], found[1]);
  EXPECT_GT(static_cast<double>(found[0]), 0.99 * static_cast<double>(ground));
}

// A car's bonnet seen over the shadow its front casts: a slab of returns 0.6 m up, from 20.0 to
// 20.3 m, with no ground returns from 18.5 m to it and the ground again 0.3 m past it. From the
// last ground before the shadow the slab climbs 22 degrees, under max_slope_deg, and spans less
// than the distance threshold: it passed for a slope until a cell dropping back to the road within
// the five cells out (a metre) also ended the ground. A steady slope does not fall away so soon.
TEST(GroundSegmenter, SlopeFollowingEndsWhereTheNextCellDropsBack) {
  constexpr float kSensorHeight = 1.73f, kBonnet = 0.6f;
  constexpr float kDegree = 3.14159265f / 180.f;
  std::vector<float> xyz;
  std::vector<bool> is_bonnet;
  auto add = [&](float range, float azimuth_deg, float height) {
    xyz.insert(xyz.end(), {range * std::cos(azimuth_deg * kDegree),
                           range * std::sin(azimuth_deg * kDegree), height - kSensorHeight});
    is_bonnet.push_back(height > 0.f);
  };
  for (float azimuth = -10.f; azimuth <= 10.f; azimuth += 0.1f) {
    const bool behind_the_car = std::fabs(azimuth) < 2.f;
    for (float range = 3.f; range < 40.f; range += 0.1f) {
      if (behind_the_car && range > 18.5f && range < 20.6f) continue;  // the front's shadow
      add(range, azimuth, 0.f);
    }
    if (behind_the_car)
      for (float range = 20.f; range <= 20.3f; range += 0.05f) add(range, azimuth, kBonnet);
  }
  PlaneFitParams params;
  params.sensor_height_m = kSensorHeight;
  params.beam_spacing_deg = 1.f;  // a step of up to 0.86 m from the shadow's edge to the slab
  const auto ground =
      segment_ground(PointView::packed(xyz.data(), is_bonnet.size()), params).ground;
  std::size_t bonnet = 0, bonnet_ground = 0, road = 0, road_ground = 0;
  for (std::size_t i = 0; i < is_bonnet.size(); ++i) {
    (is_bonnet[i] ? bonnet : road) += 1;
    (is_bonnet[i] ? bonnet_ground : road_ground) += ground[i] != 0;
  }
  std::printf("  bonnet called ground %zu of %zu, road %zu of %zu\n", bonnet_ground, bonnet,
              road_ground, road);
  EXPECT_EQ(bonnet_ground, 0u);
  EXPECT_GT(static_cast<double>(road_ground), 0.99 * static_cast<double>(road));
}

// Slope following hands its fronts from ring to ring along azimuth bins: the labels must not
// depend on how the rings' areas are spread over threads.
TEST(GroundSegmenter, SlopeFollowingIsTheSameOnAnyThreadCount) {
  for (const char* name : {"embankment", "ditch", "hills"}) {
    const sim::Scenario s = sim::scenario(name);
    const sim::Scan scan = sim::simulate(s, kSeed);
    PlaneFitParams params;
    params.sensor_height_m = s.mount.height_m;
    params.num_threads = 1;
    const auto one = segment_ground(view_of(scan), params).ground;
    for (int threads : {2, 3, 4}) {
      params.num_threads = threads;
      EXPECT_EQ(segment_ground(view_of(scan), params).ground, one) << name << " " << threads;
    }
  }
}

TEST(GroundSegmenter, BuiltInScenariosReachFloors) {
  for (const char* name : {"urban_flat", "hills", "tilted_5deg", "crowded", "sparse_vlp16",
                           "embankment", "ditch", "road_cut"}) {
    const sim::Scenario s = sim::scenario(name);
    const sim::Scan scan = sim::simulate(s, kSeed);
    PlaneFitParams params;
    params.sensor_height_m = s.mount.height_m;
    const auto ground = segment_ground(view_of(scan), params).ground;
    const eval::Confusion c = score(scan, ground, s.mount.height_m);
    print_scores(name, c);
    EXPECT_GT(c.f1(), 0.85) << name;
  }
}

// ---- bad input
// -----------------------------------------------------------------------------------

TEST(GroundSegmenter, NonFinitePointsAreNeverGroundAndCounted) {
  sim::Scan scan = sim::simulate(sim::scenario("urban_flat"), kSeed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<std::size_t> corrupted;
  for (std::size_t i = 0; i < scan.size(); i += 97) {
    scan.xyz[3 * i + (i % 3)] = (i % 2) ? nan : -inf;
    corrupted.push_back(i);
  }
  const SegmentationResult result = segment_ground(view_of(scan), PlaneFitParams{});
  for (const std::size_t i : corrupted) EXPECT_EQ(result.ground[i], 0) << "point " << i;
  EXPECT_EQ(result.non_finite_count, corrupted.size());
  EXPECT_GT(score(scan, result.ground).f1(), 0.85);  // the rest is still segmented
  // A cloud of nothing but non-finite points.
  const std::vector<float> all_nan(30, nan);
  const SegmentationResult none = segment_ground(PointView::packed(all_nan.data(), 10), {});
  EXPECT_EQ(none.ground, std::vector<std::uint8_t>(10, 0));
  EXPECT_EQ(none.non_finite_count, 10u);
}

// Points at exactly (0, 0, 0) are the padding drivers put where a beam saw nothing (an organized
// Ouster cloud, RELLIS-3D). In a frame whose origin lies near the ground (the shipped Ouster
// samples: 0.08 m over it) the first ring's plane classified them ground. They are no returns:
// never ground, counted with the non-finite points, and the other points' labels are those of
// the scan without them; in the sensor frame and through a pose's shift alike.
TEST(GroundSegmenter, PaddingAtTheOriginIsNeverGround) {
  sim::Scenario scenario = sim::scenario("urban_flat");
  scenario.mount.height_m = 0.1f;  // the origin 0.1 m over the ground
  const sim::Scan scan = sim::simulate(scenario, kSeed);
  constexpr std::size_t kPadding = 5000;
  const std::size_t returns = scan.size(), points = returns + kPadding;
  PlaneFitParams params;
  params.sensor_height_m = 0.1f;
  for (const float shift_m : {0.f, 0.5f}) {
    params.sensor_pose.z_m = shift_m;  // 0.5: the cloud's frame 0.5 m under the sensor
    std::vector<float> bare = scan.xyz;
    for (std::size_t i = 0; i < returns; ++i) bare[3 * i + 2] += shift_m;
    std::vector<float> cloud = bare;
    cloud.insert(cloud.end(), 3 * kPadding, 0.f);
    const SegmentationResult with = segment_ground(PointView::packed(cloud.data(), points), params);
    const SegmentationResult without =
        segment_ground(PointView::packed(bare.data(), returns), params);
    EXPECT_EQ(with.non_finite_count, kPadding) << "shift " << shift_m;
    EXPECT_EQ(with.diagnosis.finite_count, returns) << "shift " << shift_m;
    std::size_t padding_ground = 0;
    for (std::size_t i = returns; i < points; ++i) padding_ground += with.ground[i];
    EXPECT_EQ(padding_ground, 0u) << "shift " << shift_m;
    EXPECT_TRUE(std::equal(without.ground.begin(), without.ground.end(), with.ground.begin()))
        << "shift " << shift_m;
    EXPECT_GT(score(scan, without.ground, 0.1f).f1(), 0.9) << "shift " << shift_m;
  }
}

TEST(GroundSegmenter, EmptyCloudGivesEmptyResult) {
  const SegmentationResult result = segment_ground(PointView{}, PlaneFitParams{});
  EXPECT_TRUE(result.ground.empty());
  EXPECT_EQ(result.planes.size(), AreaGrid(AreaLayout{}).area_count());
  for (const Plane& p : result.planes) EXPECT_EQ(p.status, AreaStatus::kEmpty);
  // An empty index list on a non-empty cloud.
  const std::vector<float> xyz = {5.f, 0.f, -1.73f};
  const std::int32_t dummy = 0;
  const SegmentationResult none =
      segment_ground(PointView::packed(xyz.data(), 1), IndexSpan{&dummy, 0}, PlaneFitParams{});
  EXPECT_TRUE(none.ground.empty());
}

TEST(GroundSegmenter, IndexOutOfRangeThrows) {
  const test::TinyCloud tiny = test::ground_with_boxes(1);
  const PointView view = PointView::packed(tiny.xyz.data(), tiny.size());
  for (const std::int32_t bad :
       {static_cast<std::int32_t>(tiny.size()), -1, std::numeric_limits<std::int32_t>::min()}) {
    const std::vector<std::int32_t> indices = {0, 1, bad, 2};
    try {
      segment_ground(view, IndexSpan{indices.data(), indices.size()}, PlaneFitParams{});
      FAIL() << "index " << bad << " accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(std::to_string(bad)), std::string::npos)
          << error.what();
    }
  }
}

TEST(GroundSegmenter, InvalidParamsThrowNamingTheField) {
  const test::TinyCloud tiny = test::ground_with_boxes(1);
  const PointView view = PointView::packed(tiny.xyz.data(), tiny.size());
  PlaneFitParams bad;
  bad.distance_threshold_m = -1.f;
  try {
    segment_ground(view, bad);
    FAIL() << "negative distance threshold accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("distance_threshold_m"), std::string::npos);
  }
  PlaneFitParams nan_height;
  nan_height.sensor_height_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(segment_ground(view, nan_height), std::invalid_argument);
}

TEST(GroundSegmenter, AllPointsInOneAreaOrOutOfRange) {
  // Every point in one area: the rest of the grid is empty, the area still fitted.
  test::Rng rng(9);
  std::vector<float> xyz;
  for (int i = 0; i < 500; ++i) {
    xyz.push_back(static_cast<float>(rng.uniform(5.0, 5.5)));
    xyz.push_back(static_cast<float>(rng.uniform(0.1, 0.4)));
    xyz.push_back(static_cast<float>(-1.73 + 0.01 * rng.normal()));
  }
  const SegmentationResult one = segment_ground(PointView::packed(xyz.data(), 500), {});
  std::size_t non_empty = 0, ground = 0;
  for (const Plane& p : one.planes) non_empty += p.status != AreaStatus::kEmpty;
  for (const auto g : one.ground) ground += g;
  EXPECT_EQ(non_empty, 1u);
  EXPECT_GT(ground, 450u);
  // Every point beyond max range: classified against the last ring (classify_out_of_range) or not.
  for (std::size_t i = 0; i < 500; ++i) xyz[3 * i] += 100.f;
  PlaneFitParams params;
  const SegmentationResult far = segment_ground(PointView::packed(xyz.data(), 500), params);
  EXPECT_EQ(far.ground.size(), 500u);
  params.classify_out_of_range = false;
  const SegmentationResult far_off = segment_ground(PointView::packed(xyz.data(), 500), params);
  EXPECT_EQ(far_off.ground, std::vector<std::uint8_t>(500, 0));
}

// The column check's window rests on this estimate of how far apart in azimuth a beam's returns
// lie, from the mount sample (every `stride`-th return): 64 beams 0.4 degrees apart from -24
// degrees, M returns per beam evenly around the sensor, 20 m out, sampled every 7th; then a
// pattern without beams (uniform over 360 x 59 degrees). Within 15 %: the elevation span is
// trimmed to its 2nd-98th percentiles and read off 0.9-degree bins.
TEST(ColumnWindow, AzimuthSpacingOfReturnsMatchesTheScansLayout) {
  for (const int per_beam : {2000, 400, 200}) {
    std::vector<float> x, y, z;
    constexpr int kStride = 7;
    for (int i = 0, beam = 0; beam < 64; ++beam)
      for (int k = 0; k < per_beam; ++k, ++i) {
        if (i % kStride != 0) continue;
        const double elevation = (-24.0 + 0.4 * beam) * M_PI / 180.0;
        const double azimuth = 2.0 * M_PI * (k + 0.5) / per_beam;
        x.push_back(static_cast<float>(20.0 * std::cos(azimuth)));
        y.push_back(static_cast<float>(20.0 * std::sin(azimuth)));
        z.push_back(static_cast<float>(20.0 * std::tan(elevation)));
      }
    const PointColumns sample{x.data(), y.data(), z.data(), x.size()};
    const double expected = 360.0 / per_beam;
    EXPECT_NEAR(detail::azimuth_return_spacing_deg(sample, kStride, 0.4f), expected,
                0.15 * expected)
        << per_beam << " returns per beam";
  }
  test::Rng rng(3);
  std::vector<float> x, y, z;
  constexpr int kStride = 10, kReturns = 20000;
  for (int k = 0; k < kReturns / kStride; ++k) {
    const double azimuth = 2.0 * M_PI * rng.uniform();
    const double elevation = (-7.0 + 59.0 * rng.uniform()) * M_PI / 180.0;
    x.push_back(static_cast<float>(20.0 * std::cos(azimuth)));
    y.push_back(static_cast<float>(20.0 * std::sin(azimuth)));
    z.push_back(static_cast<float>(20.0 * std::tan(elevation)));
  }
  const PointColumns pattern{x.data(), y.data(), z.data(), x.size()};
  const double even = std::sqrt(360.0 * 59.0 / kReturns);  // 1.03 degrees
  EXPECT_NEAR(detail::azimuth_return_spacing_deg(pattern, kStride, 0.f), even, 0.15 * even);
  // Too few points to say: 0, no window.
  const PointColumns few{x.data(), y.data(), z.data(), 49};
  EXPECT_EQ(detail::azimuth_return_spacing_deg(few, kStride, 0.f), 0.f);
}

// One row of six azimuth bins 15 m out (a point's cell is its bin; y is the point's index), for
// points_clear_of_feet(): see the tests below.
struct SixBins {
  const std::vector<std::uint32_t> bins{0, 0, 0, 1, 3, 3, 5, 5};
  const std::vector<float> z{-1.70f, -1.35f, -0.90f, -1.70f, -1.70f, -1.62f, -1.70f, 0.50f};
  std::vector<float> x = std::vector<float>(z.size(), 15.f), y = indices();
  const PointColumns area{x.data(), y.data(), z.data(), z.size()};
  const detail::CellBox box{0, 0, 6, 1};
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();

 private:
  std::vector<float> indices() const {
    std::vector<float> v(z.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = static_cast<float>(k);
    return v;
  }
};

// A sparse scan's fits leave out the feet of walls and cars (points_clear_of_feet()). SixBins,
// the defaults' 0.2 m gap:
// - bin 0: ground at -1.70 under a wall's returns at -1.35 and -0.90: the ground return is a foot,
//   the wall's returns (above their column's lowest level) are not;
// - bin 1: ground alone, beside bin 0: a foot only when the column takes in the bins beside it;
// - bin 3: ground and a return 0.08 m over it (noise, no rise): both kept;
// - bin 5: ground under a canopy 2.2 m over it: no open ground, a foot too; the canopy kept.
TEST(ClearOfFeet, LeavesOutThePointsSomethingStandsOver) {
  PlaneFitParams params;
  const SixBins six;
  const auto& bins = six.bins;
  const auto &x = six.x, &z = six.z;
  const auto& up = six.up;
  const auto& area = six.area;
  const auto& box = six.box;
  for (const std::uint32_t window : {1u, 0u}) {
    const detail::AreaContext ctx{params, up, 2.7f, 80.f, 1.7f, 0.5f, window};
    detail::AreaScratch scratch;
    scratch.point_cell = bins;
    detail::CoordinateColumns clear;
    const std::uint32_t kept = detail::points_clear_of_feet(ctx, area, box, scratch, clear);
    // The kept points by their y (their index), in order.
    std::vector<float> kept_y(clear.y.begin(), clear.y.begin() + kept);
    const std::vector<float> expected =
        window == 1 ? std::vector<float>{1, 2, 4, 5, 7} : std::vector<float>{1, 2, 3, 4, 5, 7};
    EXPECT_EQ(kept_y, expected) << "window " << window;
    for (std::uint32_t k = 0; k < kept; ++k) {
      const auto i = static_cast<std::size_t>(clear.y[k]);
      EXPECT_EQ(clear.x[k], x[i]);
      EXPECT_EQ(clear.z[k], z[i]);
    }
  }
}

// With sparse_foot_reach_m, the feet whose return over them lies within the reach are flagged for
// the labels too (unfooted_labels()), in the same six bins: the ground of bins 0 and 1 (the
// wall's return 0.35 m over it) is not ground; the canopy 2.2 m over bin 5's ground is beyond a
// 2 m reach, so that ground stays ground, as does everything with a reach of 0 (the default).
TEST(ClearOfFeet, FeetWithinTheReachAreNotGround) {
  const SixBins six;
  const auto& bins = six.bins;
  const auto& z = six.z;
  const auto& up = six.up;
  const auto& area = six.area;
  const auto& box = six.box;
  for (const float reach : {2.f, 10.f}) {
    PlaneFitParams params;
    params.sparse_foot_reach_m = reach;
    const detail::AreaContext ctx{params, up, 2.7f, 80.f, 1.7f, 0.5f, 1};
    detail::AreaScratch scratch;
    scratch.point_cell = bins;
    detail::CoordinateColumns clear;
    detail::points_clear_of_feet(ctx, area, box, scratch, clear);
    scratch.point_label.assign(z.size(), 1);
    detail::unfooted_labels(static_cast<std::uint32_t>(z.size()), scratch);
    const std::vector<std::uint8_t> expected =
        reach == 2.f ? std::vector<std::uint8_t>{0, 1, 1, 0, 1, 1, 1, 1}
                     : std::vector<std::uint8_t>{0, 1, 1, 0, 1, 1, 0, 1};
    EXPECT_EQ(std::vector<std::uint8_t>(scratch.point_label.begin(),
                                        scratch.point_label.begin() + z.size()),
              expected)
        << "reach " << reach;
  }
  // Off: no flags are made.
  PlaneFitParams params;
  const detail::AreaContext ctx{params, up, 2.7f, 80.f, 1.7f, 0.5f, 1};
  detail::AreaScratch scratch;
  scratch.point_cell = bins;
  detail::CoordinateColumns clear;
  detail::points_clear_of_feet(ctx, area, box, scratch, clear);
  EXPECT_TRUE(scratch.point_foot.empty());
}

// Feet by distance (surface_feet.h, sparse_surface_m): a wall along x = 20 m, seen as a sparse
// scan sees it (a scan line climbing it: returns 0.6, 1.0 and 1.4 m up, 0.3 m apart; one more
// 0.5 m up, 0.9 m along), and ground points by it, on the plane z = 0 (heights = z).
struct WallBy {
  //                               0      1      2      3      4      5    wall: 6     7     8     9
  const std::vector<float> x{20.02f, 20.01f, 19.88f, 17.0f, 20.05f, 18.5f, 20.f, 20.f, 20.f, 20.f};
  const std::vector<float> y{0.0f, -0.3f, 0.15f, 0.0f, 1.5f, 0.0f, 0.0f, 0.3f, 0.6f, 1.5f};
  const std::vector<float> z{0.05f, 0.05f, 0.02f, 0.0f, 0.05f, 0.1f, 0.6f, 1.0f, 1.4f, 0.5f};
  const PointColumns area{x.data(), y.data(), z.data(), z.size()};
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  PlaneFitParams params = surface_params();

  detail::AreaContext context() const { return {params, up, 2.7f, 80.f, 1.7f, 0.5f, 1}; }
  // A scratch with the points sorted for the searches, and the labels given (the rest 0).
  detail::AreaScratch sorted(std::vector<std::uint8_t> labels = {}) const {
    detail::AreaScratch scratch;
    detail::sort_for_surfaces(area, scratch);
    labels.resize(z.size(), 0);
    scratch.point_label = labels;
    return scratch;
  }

 private:
  static PlaneFitParams surface_params() {
    PlaneFitParams p;
    p.sparse_surface_m = 0.04f;
    p.sparse_foot_reach_m = 10.f;
    return p;
  }
};

// A candidate is a foot within sparse_surface_m of a return over it (0: 0.02 m), or of the line
// through the two nearest such returns (1: 0.30 m along the wall short of its lowest return,
// 0.01 m off its line);
// not the ground 0.12 m before the wall (2), open ground (3), nor a candidate 0.05 m from a return
// with no second one within 0.8 m to give the surface a direction (4). A polar column a degree
// wide (0.35 m at 20 m) would have held 0, 1 and 2 with the wall's returns alike.
TEST(SurfaceFeet, TheGroundBeforeAWallIsGroundAndItsFootIsNot) {
  WallBy wall;
  const std::vector<std::uint8_t> candidates{1, 1, 1, 1, 1, 1};
  detail::AreaScratch scratch = wall.sorted(candidates);
  scratch.plane_height = wall.z;
  detail::unfoot_by_surfaces(wall.context(), wall.area, scratch);
  EXPECT_EQ(scratch.point_label, (std::vector<std::uint8_t>{0, 0, 1, 1, 1, 1, 0, 0, 0, 0}));
  // A wider tolerance takes the ground before the wall too, and 4, 0.05 m from its return.
  wall.params.sparse_surface_m = 0.15f;
  scratch.point_label = wall.sorted(candidates).point_label;
  detail::unfoot_by_surfaces(wall.context(), wall.area, scratch);
  EXPECT_EQ(scratch.point_label, (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 1, 0, 0, 0, 0}));
}

// The fits leave out every point with a return column_gap_m or more over it within 0.5 m: all of
// the wall's but its top and its lone return (nothing over them), and the ground by it; the open
// ground 3 m off and 1.5 m off are kept, in order.
TEST(SurfaceFeet, TheFitsLeaveOutPointsWithAReturnOverThem) {
  const WallBy wall;
  detail::AreaScratch scratch = wall.sorted();
  detail::CoordinateColumns clear;
  const std::uint32_t kept =
      detail::points_clear_of_surfaces(wall.context(), wall.area, scratch, clear);
  ASSERT_EQ(kept, 4u);
  const std::vector<float> kept_z(clear.z.begin(), clear.z.begin() + kept);
  EXPECT_EQ(kept_z, (std::vector<float>{0.0f, 0.1f, 1.4f, 0.5f}));
  EXPECT_EQ(clear.x[0], 17.f);
  EXPECT_EQ(clear.x[1], 18.5f);
}

// Slope following's points with a return column_gap_m or more over them within 1 m are not
// ground (2, 0.19 m from the wall); one 1.5 m off stays (5), and the plane's own ground is left
// as it is, returns over it or not (1).
TEST(SurfaceFeet, FollowedPointsUnderASurfaceAreNotGround) {
  const WallBy wall;
  const std::vector<std::uint8_t> plane_label{0, 1, 0, 1, 0, 0, 0, 0, 0, 0};
  detail::AreaScratch scratch = wall.sorted({0, 1, 1, 1, 0, 1});  // following added 2 and 5
  detail::unfollow_under_surfaces(wall.context(), wall.area, plane_label.data(), scratch);
  EXPECT_EQ(scratch.point_label, (std::vector<std::uint8_t>{0, 1, 0, 1, 0, 1, 0, 0, 0, 0}));
}

// Too few fitting points for a plane (min_fit_points 8), enough for a height: an area 30-32 m out
// with four ground returns 0.25 m above its neighbour's plane (tilted 2 degrees), a return 0.3 m
// over them (a car's sill: above the lowest by more than the distance threshold, so not averaged)
// and a roof 1.2 m up (beyond the prediction margin, not a candidate). The area keeps the
// neighbour's normal through the four returns' mean; a step of 0.45 m (over max_height_step_m)
// up or down, one return, or min_height_fit_points = min_fit_points (off) borrow the plane.
TEST(HeightFit, FewGroundReturnsSetTheAreasHeightUnderItsNeighboursNormal) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  const float tilt = 2.f * static_cast<float>(M_PI) / 180.f;
  Plane prior;
  prior.normal = Eigen::Vector3f(-std::sin(tilt), 0.f, std::cos(tilt));
  prior.d = 1.7f * std::cos(tilt);  // through (0, 0, -1.7), rising along x
  prior.status = AreaStatus::kFitted;
  const std::vector<float> ground_x{30.f, 30.6f, 31.3f, 32.f}, ground_y{-1.f, 0.4f, -0.3f, 1.1f};
  auto area_at = [&](float step, std::size_t ground_returns, std::vector<float>& x,
                     std::vector<float>& y, std::vector<float>& z) {
    x.clear(), y.clear(), z.clear();
    for (std::size_t k = 0; k < ground_returns; ++k) {
      x.push_back(ground_x[k]), y.push_back(ground_y[k]);
      z.push_back(prior.height_at(ground_x[k], ground_y[k]) + step);
    }
    for (const float over : {0.3f, 1.2f}) {
      x.push_back(31.f), y.push_back(0.f), z.push_back(prior.height_at(31.f, 0.f) + step + over);
    }
    return PointColumns{x.data(), y.data(), z.data(), z.size()};
  };
  auto fit = [&](const PlaneFitParams& params, const PointColumns& area) {
    const detail::AreaContext ctx{params, up, 2.7f, 80.f, 1.7f, 0.5f, 0};
    detail::AreaScratch scratch;
    return detail::fit_area(ctx, area, prior, scratch);
  };
  PlaneFitParams params;
  std::vector<float> x, y, z;
  const Plane plane = fit(params, area_at(0.25f, 4, x, y, z));
  EXPECT_EQ(plane.status, AreaStatus::kFitted);
  EXPECT_EQ(plane.fit_point_count, 4u);
  EXPECT_EQ(plane.area_point_count, 6u);
  EXPECT_TRUE(plane.normal.isApprox(prior.normal));
  EXPECT_EQ(plane.eigenvalues, Eigen::Vector3f::Zero());
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_NEAR(plane.signed_distance(x[k], y[k], z[k]), 0.f, 1e-4f) << "return " << k;
  EXPECT_NEAR(plane.height_at(31.f, 0.f), prior.height_at(31.f, 0.f) + 0.25f, 1e-4f);
  EXPECT_NEAR(plane.centroid.x(), (30.f + 30.6f + 31.3f + 32.f) / 4.f, 1e-4f);

  auto expect_borrowed = [&](const Plane& p, const char* what) {
    EXPECT_EQ(p.status, AreaStatus::kBorrowed) << what;
    EXPECT_EQ(p.fit_point_count, 0u) << what;
    EXPECT_EQ(p.normal, prior.normal) << what;
    EXPECT_EQ(p.d, prior.d) << what;
  };
  expect_borrowed(fit(params, area_at(0.45f, 4, x, y, z)), "0.45 m up");
  expect_borrowed(fit(params, area_at(-0.45f, 4, x, y, z)), "0.45 m down");
  // One return: the sill 0.3 m over it is within the prediction margin too, but more than the
  // distance threshold above the lowest, so one point is all the height has.
  expect_borrowed(fit(params, area_at(0.25f, 1, x, y, z)), "one return");
  PlaneFitParams off = params;
  off.min_height_fit_points = off.min_fit_points;
  expect_borrowed(fit(off, area_at(0.25f, 4, x, y, z)), "min_height_fit_points = min_fit_points");
  PlaneFitParams five = params;
  five.min_height_fit_points = 5;
  expect_borrowed(fit(five, area_at(0.25f, 4, x, y, z)), "min_height_fit_points 5");
}

// An area crowded with objects (a row of parked cars), its ground a patch 10-11 m out between
// them: the cars' sills 8 m out, 0.3 m up, fall within the seed margin, and the fit through both
// tipped 7 degrees down outwards, a plane that the empty areas behind the cars then carried on to
// metres under the ground. On under a tenth of the area's points, it is refitted on the lowest
// points and comes out level. The same points mirrored, rising outwards (a hillside's first fit
// beside the road: as few of its area's points, among vegetation), keep their tilt.
TEST(AreaFit, AFitFallingAwayAmongObjectsIsRefittedOnTheLowestPoints) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  const Plane prior = horizontal_plane(1.8f);
  auto area = [&](bool rising, std::vector<float>& x, std::vector<float>& y,
                  std::vector<float>& z) {
    x.clear(), y.clear(), z.clear();
    auto add = [&](float px, float py, float pz) {
      x.push_back(px), y.push_back(py), z.push_back(pz);
    };
    const float ground_range = rising ? 8.f : 10.5f, sill_range = rising ? 10.5f : 8.f;
    for (int k = 0; k < 12; ++k)
      add(ground_range + 0.05f * static_cast<float>(k % 4), -1.f + 0.2f * k, -1.8f);
    for (int k = 0; k < 14; ++k)
      add(sill_range + 0.04f * static_cast<float>(k % 3), -1.2f + 0.18f * k, -1.5f);
    for (int k = 0; k < 300; ++k)  // the cars' bodies
      add(sill_range + 0.01f * static_cast<float>(k % 50), -1.2f + 0.01f * k,
          -1.2f + 0.004f * static_cast<float>(k));
    return PointColumns{x.data(), y.data(), z.data(), z.size()};
  };
  PlaneFitParams params;
  const detail::AreaContext ctx{params, up, 2.7f, 80.f, 1.8f, 0.5f, 0};
  detail::AreaScratch scratch;
  std::vector<float> x, y, z;
  const float degree = static_cast<float>(M_PI) / 180.f;
  const Plane falling = detail::fit_area(ctx, area(false, x, y, z), prior, scratch);
  EXPECT_EQ(falling.status, AreaStatus::kFitted);
  EXPECT_LT(normal_angle(falling, up), 1.f * degree);
  EXPECT_NEAR(falling.height_at(10.5f, 0.f), -1.8f, 0.05f);
  const Plane rising = detail::fit_area(ctx, area(true, x, y, z), prior, scratch);
  EXPECT_EQ(rising.status, AreaStatus::kFitted);
  EXPECT_GT(normal_angle(rising, up), 5.f * degree);
  std::printf("  falling: %.2f deg, rising: %.2f deg\n", normal_angle(falling, up) / degree,
              normal_angle(rising, up) / degree);
}

}  // namespace
}  // namespace plane_ground
