// AreaGrid (step 1, area division) against a brute-force reference: std::atan2 for the sector and a
// linear scan over the rings for the ring, on many seeded points; AreaGroups' counting sort; layout
// validation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <plane_ground/area_grid.h>

#include "core/area_groups.h"  // detail::AreaGroups
#include "test_helpers.h"

namespace plane_ground {
namespace {

using detail::AreaGroups;

constexpr double kTwoPi = 2.0 * M_PI;

// Reference azimuth in turns, in [0, 1), from std::atan2 in double.
double reference_turns(double x, double y) {
  double turns = std::atan2(y, x) / kTwoPi;
  if (turns < 0) turns += 1.0;
  return turns >= 1.0 ? 0.0 : turns;
}

// Reference ring: a linear scan for the first ring whose outer edge lies beyond r, clamped to the
// first / last ring.
std::uint32_t reference_ring(const AreaGrid& grid, double r) {
  const auto& rings = grid.rings();
  for (std::uint32_t k = 0; k < rings.size(); ++k)
    if (r < rings[k].outer_radius_m) return k;
  return static_cast<std::uint32_t>(rings.size() - 1);
}

// Distance (turns) from an azimuth to the nearest sector boundary of a ring of `sectors` sectors.
double turns_to_sector_boundary(double turns, std::uint32_t sectors) {
  const double scaled = turns * sectors;
  const double frac = scaled - std::floor(scaled);
  return std::min(frac, 1.0 - frac) / sectors;
}

// Distance (metres) from r to the nearest ring edge.
double metres_to_ring_boundary(const AreaGrid& grid, double r) {
  double best = std::numeric_limits<double>::infinity();
  for (const Ring& ring : grid.rings())
    best = std::min({best, std::fabs(r - ring.inner_radius_m), std::fabs(r - ring.outer_radius_m)});
  return best;
}

TEST(AreaGrid, DefaultLayoutIsPatchworksConcentricZoneModel) {
  const AreaGrid grid{AreaLayout{}};
  ASSERT_EQ(grid.rings().size(), 14u);  // 2 + 4 + 4 + 4
  EXPECT_EQ(grid.area_count(), 2u * 16 + 4u * 32 + 4u * 54 + 4u * 32);
  EXPECT_FLOAT_EQ(grid.min_range_m(), 2.7f);
  EXPECT_FLOAT_EQ(grid.max_range_m(), 80.f);
  // Rings tile [min, max] without gaps, and area ids are consecutive ring after ring.
  std::uint32_t next_area = 0;
  for (std::size_t k = 0; k < grid.rings().size(); ++k) {
    const Ring& ring = grid.rings()[k];
    if (k > 0) {
      EXPECT_FLOAT_EQ(ring.inner_radius_m, grid.rings()[k - 1].outer_radius_m);
    }
    EXPECT_LT(ring.inner_radius_m, ring.outer_radius_m);
    EXPECT_EQ(ring.first_area, next_area);
    for (std::uint32_t s = 0; s < ring.sectors; ++s) EXPECT_EQ(grid.ring_of_area(next_area + s), k);
    next_area += ring.sectors;
  }
  EXPECT_EQ(next_area, grid.area_count());
  EXPECT_FLOAT_EQ(grid.rings()[1].outer_radius_m, 12.3625f);
  EXPECT_EQ(grid.rings()[2].sectors, 32u);
}

TEST(AreaGrid, AreaOfMatchesBruteForceReferenceOnRandomPoints) {
  const AreaGrid grid{AreaLayout{}};
  test::Rng rng(7);
  int checked = 0, boundary_cases = 0;
  for (int i = 0; i < 200000; ++i) {
    // Ranges cover the inner gap, every zone and beyond max range; all four quadrants.
    const double r = rng.uniform(0.0, 95.0), a = rng.uniform(-M_PI, M_PI);
    const auto x = static_cast<float>(r * std::cos(a)), y = static_cast<float>(r * std::sin(a));
    const double rr = std::hypot(static_cast<double>(x), static_cast<double>(y));
    const std::uint32_t ring = reference_ring(grid, rr);
    const std::uint32_t sectors = grid.rings()[ring].sectors;
    const double turns = reference_turns(x, y);
    const auto sector = std::min(static_cast<std::uint32_t>(turns * sectors), sectors - 1);
    const std::uint32_t expected = grid.rings()[ring].first_area + sector;
    const std::uint32_t got = grid.area_of(x, y);
    if (got != expected) {
      // Only float rounding at an edge may disagree with the double-precision reference.
      const bool near_edge = metres_to_ring_boundary(grid, rr) < 1e-5 * std::max(1.0, rr) ||
                             turns_to_sector_boundary(turns, sectors) < 1e-5;
      EXPECT_TRUE(near_edge) << "x " << x << " y " << y << ": area " << got << " expected "
                             << expected;
      ++boundary_cases;
      continue;
    }
    ASSERT_EQ(grid.ring_of(static_cast<float>(rr)), ring) << "r " << rr;
    ++checked;
  }
  EXPECT_GT(checked, 199000);
  EXPECT_LT(boundary_cases, 100);
}

TEST(AreaGrid, SectorOfMatchesAtan2ExceptWithinTinyMarginOfBoundaries) {
  // detail::azimuth_turns is a polynomial arctangent: checked through sector_of against atan2 for
  // several sector counts, including one with a sector per ~0.35 degrees.
  test::Rng rng(11);
  for (const std::uint32_t sectors : {1u, 2u, 3u, 4u, 16u, 32u, 54u, 360u, 1024u}) {
    int mismatches = 0;
    for (int i = 0; i < 100000; ++i) {
      const double scale = std::pow(10.0, rng.uniform(-3.0, 2.5));  // 1 mm to 300 m
      const auto x = static_cast<float>(scale * rng.uniform(-1, 1));
      const auto y = static_cast<float>(scale * rng.uniform(-1, 1));
      const double turns = reference_turns(x, y);
      const auto expected = std::min(static_cast<std::uint32_t>(turns * sectors), sectors - 1);
      const std::uint32_t got = AreaGrid::sector_of(x, y, sectors);
      ASSERT_LT(got, sectors);
      if (got != expected) {
        ++mismatches;
        ASSERT_LT(turns_to_sector_boundary(turns, sectors), 1e-5)
            << "sectors " << sectors << " x " << x << " y " << y << ": sector " << got
            << " expected " << expected;
      }
    }
    EXPECT_LT(mismatches, 50) << "sectors " << sectors;
  }
}

TEST(AreaGrid, SectorOfPointsExactlyOnTheAxesAndDiagonals) {
  // Axis points sit exactly on sector boundaries of a 4-sector ring: each belongs to the sector
  // that starts there (azimuth measured counter-clockwise from +x, in [0, 2 pi)).
  EXPECT_EQ(AreaGrid::sector_of(5.f, 0.f, 4), 0u);
  EXPECT_EQ(AreaGrid::sector_of(0.f, 5.f, 4), 1u);
  EXPECT_EQ(AreaGrid::sector_of(-5.f, 0.f, 4), 2u);
  EXPECT_EQ(AreaGrid::sector_of(0.f, -5.f, 4), 3u);
  // Just below the +x axis is the last sector, not sector 0.
  EXPECT_EQ(AreaGrid::sector_of(5.f, -1e-4f, 4), 3u);
  EXPECT_EQ(AreaGrid::sector_of(5.f, 1e-4f, 4), 0u);
  // Diagonals in the middle of 4-sector quadrants, on boundaries of 8-sector rings.
  EXPECT_EQ(AreaGrid::sector_of(3.f, 3.f, 4), 0u);
  EXPECT_EQ(AreaGrid::sector_of(-3.f, 3.f, 4), 1u);
  EXPECT_EQ(AreaGrid::sector_of(-3.f, -3.f, 4), 2u);
  EXPECT_EQ(AreaGrid::sector_of(3.f, -3.f, 4), 3u);
  // The sensor origin has no azimuth: a defined sector (0), not a crash or NaN-driven index.
  EXPECT_EQ(AreaGrid::sector_of(0.f, 0.f, 16), 0u);
  EXPECT_EQ(AreaGrid::sector_of(-0.f, -0.f, 16), 0u);
  // One sector takes everything.
  EXPECT_EQ(AreaGrid::sector_of(-1.f, -2.f, 1), 0u);
}

TEST(AreaGrid, RingBoundariesAndOutOfRangeClamping) {
  const AreaGrid grid{AreaLayout{}};
  const auto& rings = grid.rings();
  // Points inside min_range get the first ring, beyond max_range the last.
  EXPECT_EQ(grid.ring_of(0.f), 0u);
  EXPECT_EQ(grid.ring_of(1.f), 0u);
  EXPECT_EQ(grid.ring_of(80.f), rings.size() - 1);
  EXPECT_EQ(grid.ring_of(500.f), rings.size() - 1);
  EXPECT_EQ(grid.ring_of(std::numeric_limits<float>::infinity()), rings.size() - 1);
  // Finite coordinates whose range overflows to infinity still get the last ring, never one past
  // it.
  EXPECT_EQ(grid.area_of(3e38f, 0.f), rings.back().first_area);
  EXPECT_GE(grid.area_of(-3e38f, -3e38f), rings.back().first_area);
  EXPECT_LT(grid.area_of(-3e38f, -3e38f), grid.area_count());
  EXPECT_EQ(grid.area_of(0.5f, 0.f), rings.front().first_area);
  EXPECT_EQ(grid.area_of(0.f, 0.f), rings.front().first_area);
  EXPECT_EQ(grid.area_of(200.f, 0.f), rings.back().first_area);
  EXPECT_EQ(grid.area_of(-200.f, 0.f), rings.back().first_area + rings.back().sectors / 2);
  // A radius exactly on a ring's outer edge belongs to the next ring ([inner, outer)).
  for (std::uint32_t k = 0; k + 1 < rings.size(); ++k) {
    EXPECT_EQ(grid.ring_of(rings[k].outer_radius_m), k + 1) << "ring " << k;
    EXPECT_EQ(grid.ring_of(std::nextafter(rings[k].outer_radius_m, 0.f)), k) << "ring " << k;
    EXPECT_EQ(grid.area_of(rings[k].outer_radius_m, 0.f), rings[k + 1].first_area);
  }
}

TEST(AreaGrid, NonFiniteCoordinatesFallInNoArea) {
  const AreaGrid grid{AreaLayout{}};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(grid.area_of(nan, 1.f), AreaGrid::kNoArea);
  EXPECT_EQ(grid.area_of(1.f, nan), AreaGrid::kNoArea);
  EXPECT_EQ(grid.area_of(inf, 0.f), AreaGrid::kNoArea);
  EXPECT_EQ(grid.area_of(0.f, -inf), AreaGrid::kNoArea);
  EXPECT_EQ(grid.area_of(nan, nan), AreaGrid::kNoArea);
  // A default-constructed grid has no areas at all.
  EXPECT_EQ(AreaGrid().area_of(1.f, 1.f), AreaGrid::kNoArea);
  EXPECT_EQ(AreaGrid().area_count(), 0u);
}

TEST(AreaGrid, AreaAtAndAreaAzimuthAreConsistent) {
  const AreaGrid grid{AreaLayout{}};
  for (std::uint32_t a = 0; a < grid.area_count(); ++a) {
    const std::uint32_t ring = grid.ring_of_area(a);
    const float azimuth = grid.area_azimuth(a);
    ASSERT_GE(azimuth, 0.f);
    ASSERT_LT(azimuth, static_cast<float>(kTwoPi));
    EXPECT_EQ(grid.area_at(ring, azimuth), a);
    // A point in the middle of the area (centre azimuth, mid-ring radius) maps back to it.
    const Ring& rg = grid.rings()[ring];
    const float r = 0.5f * (rg.inner_radius_m + rg.outer_radius_m);
    EXPECT_EQ(grid.area_of(r * std::cos(azimuth), r * std::sin(azimuth)), a) << "area " << a;
  }
  // area_at maps an inner area's centre to the outer ring's area that overlaps it in angle: the
  // lookup the ring-to-ring chain of planes relies on.
  const Ring& inner = grid.rings()[1];  // 16 sectors
  const Ring& outer = grid.rings()[2];  // 32 sectors
  for (std::uint32_t s = 0; s < outer.sectors; ++s) {
    const std::uint32_t a = outer.first_area + s;
    EXPECT_EQ(grid.area_at(1, grid.area_azimuth(a)), inner.first_area + s / 2);
  }
  // Azimuths at or past a full turn are clamped to the last sector, never past the ring.
  EXPECT_EQ(grid.area_at(0, static_cast<float>(kTwoPi)),
            grid.rings()[0].first_area + grid.rings()[0].sectors - 1);
}

TEST(AreaGrid, CustomLayoutMatchesReference) {
  AreaLayout layout;
  layout.min_range_m = 0.f;
  layout.zones = {{1.f, 1, 1}, {5.f, 3, 7}, {6.f, 1, 360}};
  const AreaGrid grid(layout);
  ASSERT_EQ(grid.rings().size(), 5u);
  EXPECT_EQ(grid.area_count(), 1u + 3 * 7 + 360);
  test::Rng rng(3);
  for (int i = 0; i < 20000; ++i) {
    const auto x = static_cast<float>(rng.uniform(-7, 7)),
               y = static_cast<float>(rng.uniform(-7, 7));
    const double rr = std::hypot(static_cast<double>(x), static_cast<double>(y));
    const std::uint32_t ring = reference_ring(grid, rr);
    const std::uint32_t sectors = grid.rings()[ring].sectors;
    const double turns = reference_turns(x, y);
    const auto sector = std::min(static_cast<std::uint32_t>(turns * sectors), sectors - 1);
    const std::uint32_t got = grid.area_of(x, y);
    if (got != grid.rings()[ring].first_area + sector) {
      EXPECT_TRUE(metres_to_ring_boundary(grid, rr) < 1e-5 ||
                  turns_to_sector_boundary(turns, sectors) < 1e-5)
          << x << " " << y;
    }
  }
}

// `n` area ids below `area_count`, a share `no_area` of them kNoArea.
std::vector<std::uint32_t> random_area_ids(test::Rng& rng, std::size_t n, std::uint32_t area_count,
                                           double no_area) {
  std::vector<std::uint32_t> ids(n);
  for (auto& id : ids)
    id = rng.uniform() < no_area ? AreaGrid::kNoArea
                                 : static_cast<std::uint32_t>(rng.next() % area_count);
  return ids;
}

TEST(AreaGroups, CountingSortGroupsEveryEntryExactlyOnceInAscendingOrder) {
  test::Rng rng(5);
  const std::uint32_t area_count = 37;
  std::vector<std::uint32_t> ids = random_area_ids(rng, 5000, area_count, 0.1);
  ids[0] = area_count - 1;  // the last area is not empty
  AreaGroups groups;
  groups.build(ids, area_count);
  ASSERT_EQ(groups.offsets.size(), area_count + 1u);
  EXPECT_EQ(groups.offsets.front(), 0u);
  EXPECT_EQ(groups.offsets.back(), groups.entries.size());
  const auto grouped = static_cast<std::size_t>(std::count_if(
      ids.begin(), ids.end(), [](std::uint32_t id) { return id != AreaGrid::kNoArea; }));
  EXPECT_EQ(groups.entries.size(), grouped);

  std::vector<int> seen(ids.size(), 0);
  for (std::uint32_t a = 0; a < area_count; ++a) {
    ASSERT_LE(groups.begin(a), groups.end(a));
    for (std::uint32_t k = groups.begin(a); k < groups.end(a); ++k) {
      const std::uint32_t e = groups.entries[k];
      ASSERT_LT(e, ids.size());
      EXPECT_EQ(ids[e], a) << "entry " << e << " grouped under the wrong area";
      if (k > groups.begin(a)) {
        EXPECT_LT(groups.entries[k - 1], e) << "not ascending in area " << a;
      }
      ++seen[e];
    }
    // The area holds exactly the entries with its id.
    EXPECT_EQ(groups.end(a) - groups.begin(a),
              static_cast<std::uint32_t>(std::count(ids.begin(), ids.end(), a)));
  }
  for (std::size_t e = 0; e < ids.size(); ++e)
    EXPECT_EQ(seen[e], ids[e] == AreaGrid::kNoArea ? 0 : 1) << "entry " << e;
}

// The polar pass on one thread counts block by block (start_count(), add_to_count() per block,
// finish_count()): the offsets and cursors must be count()'s, whatever the blocks' lengths, and
// a count started again must not keep the last one's.
TEST(AreaGroups, CountingInPiecesGivesCountsResult) {
  test::Rng rng(11);
  const std::uint32_t area_count = 23;
  const std::vector<std::uint32_t> ids = random_area_ids(rng, 3001, area_count, 0.05);
  AreaGroups whole;
  whole.count(ids.data(), static_cast<std::uint32_t>(ids.size()), area_count, 1, 1);
  AreaGroups pieces;
  for (int again = 0; again < 2; ++again) {
    std::uint32_t* tables = pieces.start_count(area_count, 1);
    for (std::uint32_t first = 0; first < ids.size();) {
      const auto length = std::min<std::uint32_t>(1 + static_cast<std::uint32_t>(rng.next() % 300),
                                                  static_cast<std::uint32_t>(ids.size()) - first);
      AreaGroups::add_to_count(ids.data() + first, length, area_count, tables);
      first += length;
    }
    pieces.finish_count(area_count, 1);
    EXPECT_EQ(pieces.offsets, whole.offsets) << "count " << again;
    EXPECT_EQ(pieces.cursors, whole.cursors) << "count " << again;
    EXPECT_EQ(pieces.entries.size(), whole.entries.size()) << "count " << again;
  }
}

TEST(AreaGroups, RebuildWithOtherIdsResetsTheGrouping) {
  AreaGroups groups;
  groups.build({2, 2, 0, 1, 2}, 3);
  EXPECT_EQ(groups.entries, (std::vector<std::uint32_t>{2, 3, 0, 1, 4}));
  EXPECT_EQ(groups.offsets, (std::vector<std::uint32_t>{0, 1, 2, 5}));
  // A second build on the same object (buffers reused) must not keep anything of the first.
  groups.build({AreaGrid::kNoArea, 1, AreaGrid::kNoArea}, 2);
  EXPECT_EQ(groups.entries, (std::vector<std::uint32_t>{1}));
  EXPECT_EQ(groups.offsets, (std::vector<std::uint32_t>{0, 0, 1}));
  groups.build({}, 4);
  EXPECT_TRUE(groups.entries.empty());
  EXPECT_EQ(groups.offsets, (std::vector<std::uint32_t>(5, 0)));
  groups.build({AreaGrid::kNoArea, AreaGrid::kNoArea}, 1);
  EXPECT_TRUE(groups.entries.empty());
  EXPECT_EQ(groups.begin(0), groups.end(0));
}

// The message of the invalid_argument `layout` throws from validate() (empty if none).
std::string validation_error(const AreaLayout& layout) {
  try {
    layout.validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return {};
}

TEST(AreaLayout, ValidateNamesTheOffendingField) {
  EXPECT_EQ(validation_error(AreaLayout{}), "");

  AreaLayout zero_rings;
  zero_rings.zones[1].rings = 0;
  EXPECT_NE(validation_error(zero_rings).find("layout.zones[1].rings"), std::string::npos)
      << validation_error(zero_rings);

  AreaLayout zero_sectors;
  zero_sectors.zones[3].sectors = 0;
  EXPECT_NE(validation_error(zero_sectors).find("layout.zones[3].sectors"), std::string::npos)
      << validation_error(zero_sectors);

  AreaLayout not_increasing;
  not_increasing.zones[2].outer_radius_m = not_increasing.zones[1].outer_radius_m;
  EXPECT_NE(validation_error(not_increasing).find("layout.zones[2].outer_radius_m"),
            std::string::npos)
      << validation_error(not_increasing);

  AreaLayout inside_min_range;
  inside_min_range.zones[0].outer_radius_m = 1.f;  // below min_range_m = 2.7
  EXPECT_NE(validation_error(inside_min_range).find("layout.zones[0].outer_radius_m"),
            std::string::npos);

  AreaLayout nan_radius;
  nan_radius.zones[0].outer_radius_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(validation_error(nan_radius).find("layout.zones[0].outer_radius_m"), std::string::npos);

  AreaLayout nan_min;
  nan_min.min_range_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(validation_error(nan_min).find("layout.min_range_m"), std::string::npos);

  AreaLayout negative_min;
  negative_min.min_range_m = -1.f;
  EXPECT_NE(validation_error(negative_min).find("layout.min_range_m"), std::string::npos);

  AreaLayout inf_radius;
  inf_radius.zones.back().outer_radius_m = std::numeric_limits<float>::infinity();
  EXPECT_NE(validation_error(inf_radius).find("outer_radius_m"), std::string::npos);

  AreaLayout no_zones;
  no_zones.zones.clear();
  EXPECT_NE(validation_error(no_zones).find("layout.zones"), std::string::npos);

  AreaLayout huge;
  huge.zones = {{80.f, 100000, 100000}};
  EXPECT_NE(validation_error(huge).find("layout.zones"), std::string::npos);

  // The prefix names the enclosing struct.
  try {
    zero_rings.validate("PlaneFitParams.layout");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("PlaneFitParams.layout.zones[1].rings"),
              std::string::npos);
  }
  // The grid refuses a bad layout instead of building a broken one.
  EXPECT_THROW(AreaGrid{zero_sectors}, std::invalid_argument);
  EXPECT_THROW(AreaGrid{nan_min}, std::invalid_argument);
}

}  // namespace
}  // namespace plane_ground
