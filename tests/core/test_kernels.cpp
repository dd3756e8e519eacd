// The SIMD kernels (src/core/kernels/kernels.h) one at a time: each AVX2 copy against its portable
// copy on the same inputs, bit for bit, and the portable copy against a plain loop. Inputs cover
// the lengths around the vector widths (the AVX2 copies finish on the portable code past their last
// full vector) and the special floats a scan holds (NaN, infinities, values on a bound). Without
// AVX2 on this CPU or in this build the comparisons skip, saying so, and the plain-loop checks
// still run. The whole pipeline is compared the same way in
// GroundSegmenter.Avx2KernelsGiveThePortableCodesBits (test_ground_segmenter.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <plane_ground/area_grid.h>
#include <plane_ground/plane_fit_params.h>
#include <plane_ground/impl/filter_support.hpp>

#include "core/core_support.h"
#include "core/kernels/kernels.h"

namespace plane_ground {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Lengths around the widths of 8 and 32 lanes, and one long enough for many full vectors.
const std::size_t kLengths[] = {0, 1, 7, 8, 9, 15, 16, 17, 31, 32, 33, 64, 65, 1000};

// A fixed-seed generator (the same inputs on every run).
struct Random {
  std::uint32_t state;
  std::uint32_t next() { return state = state * 1664525u + 1013904223u; }
  // Uniform in [low, high).
  float uniform(float low, float high) {
    return low + (high - low) * static_cast<float>(next() >> 8) / 16777216.f;
  }
};

// Restores the default (AVX2 where the CPU has it) whatever a test did.
struct Avx2Default {
  ~Avx2Default() { detail::use_avx2_kernels(true); }
};

// Floats compared as bits: NaN equals NaN, -0 differs from +0.
bool same_bits(float a, float b) {
  std::uint32_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

TEST(Kernels, LookupAreasAvx2GivesThePortableIds) {
  if (!detail::use_avx2_kernels(true)) GTEST_SKIP() << "this CPU (or build) has no AVX2 kernels";
  Avx2Default restore;
  // The default layout, and layouts of 1 to 16 rings (the most the AVX2 lookup takes).
  std::vector<AreaLayout> layouts = {PlaneFitParams{}.effective_layout()};
  for (const std::uint32_t rings : {1u, 3u, 4u, 5u, 8u, 12u, 16u}) {
    PlaneFitParams params;
    params.layout.zones = {{60.f, rings, 7}};
    layouts.push_back(params.effective_layout());
  }
  Random random{99};
  for (const AreaLayout& layout : layouts) {
    const AreaGrid grid(layout);
    const detail::RingTable table = detail::RingTable::make(grid);
    ASSERT_TRUE(table.usable);
    for (const std::size_t n : kLengths) {
      std::vector<float> range(n), turns(n);
      std::vector<std::uint8_t> finite(n);
      for (std::size_t i = 0; i < n; ++i) {
        // Every ring edge and a float step either side of it, and ranges anywhere.
        const Ring& ring = grid.rings()[random.next() % grid.rings().size()];
        const float edge = random.next() % 2 ? ring.inner_radius_m : ring.outer_radius_m;
        switch (random.next() % 4) {
          case 0:
            range[i] = edge;
            break;
          case 1:
            range[i] = std::nextafter(edge, 0.f);
            break;
          case 2:
            range[i] = std::nextafter(edge, kInf);
            break;
          default:
            range[i] = random.uniform(0.f, 1.5f * grid.max_range_m());
        }
        turns[i] = random.uniform(0.f, 1.f);
        finite[i] = random.next() % 9 != 0;
      }
      std::vector<std::uint32_t> vector(n, 7), portable(n, 7);
      detail::lookup_areas_avx2(grid, table, range.data(), turns.data(), finite.data(), n,
                                vector.data());
      detail::lookup_areas_portable(grid, range.data(), turns.data(), finite.data(), 0, n,
                                    portable.data());
      EXPECT_EQ(vector, portable) << grid.rings().size() << " rings, n " << n;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t expected =
            finite[i] ? grid.area_of_polar(range[i], turns[i]) : AreaGrid::kNoArea;
        ASSERT_EQ(portable[i], expected) << "entry " << i;
      }
    }
  }
}

// Heights as an area holds them: most near the bound, some on it, NaN (not classified) and
// infinities.
std::vector<float> heights_near(float bound, std::size_t n, Random& random) {
  std::vector<float> values(n);
  for (float& v : values) {
    switch (random.next() % 8) {
      case 0:
        v = bound;
        break;
      case 1:
        v = kNaN;
        break;
      case 2:
        v = random.next() % 2 ? kInf : -kInf;
        break;
      default:
        v = bound + random.uniform(-1.f, 1.f);
    }
  }
  return values;
}

TEST(Kernels, KeepAtMostMatchesAPlainLoopWithAndWithoutAvx2) {
  Avx2Default restore;
  Random random{4242};
  for (const std::size_t n : kLengths) {
    const float bound = 0.25f;
    const std::vector<float> values = heights_near(bound, n, random);
    std::vector<float> expected;
    for (const float v : values)
      if (v <= bound) expected.push_back(v);
    for (const bool avx2 : {true, false}) {
      if (detail::use_avx2_kernels(avx2) != avx2) continue;  // no AVX2 here
      std::vector<float> out(n + 8, -7.f);
      out.resize(detail::keep_at_most(values.data(), n, bound, out.data()));
      ASSERT_EQ(out.size(), expected.size()) << "n " << n << (avx2 ? ", AVX2" : ", portable");
      for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_TRUE(same_bits(out[i], expected[i])) << "n " << n << " value " << i;
    }
  }
}

TEST(Kernels, ScreenCandidatesAvx2GivesThePortableCandidates) {
  if (!detail::use_avx2_kernels(true)) GTEST_SKIP() << "this CPU (or build) has no AVX2 kernels";
  Random random{31337};
  // A tilted prior, the fitting range 2.7-80 m, heights in [-0.5, 0.3] m above it.
  const float nx = 0.03f, ny = -0.02f, nz = std::sqrt(1.f - nx * nx - ny * ny), nd = 1.73f;
  const detail::Screen screen{nx, ny, nz, nd, 1.f / nz, 2.7f * 2.7f, 80.f * 80.f, -0.5f, 0.3f};
  for (const std::size_t n : kLengths) {
    std::vector<float> x(n), y(n), z(n);
    for (std::size_t k = 0; k < n; ++k) {
      x[k] = random.uniform(-90.f, 90.f), y[k] = random.uniform(-90.f, 90.f);
      z[k] = random.uniform(-2.5f, -1.f);
      // On the range's bounds: x^2 + y^2 is the bound's square, bit for bit.
      if (random.next() % 7 == 0) x[k] = random.next() % 2 ? 2.7f : -80.f, y[k] = 0.f;
      if (random.next() % 11 == 0) z[k] = kNaN;
      if (random.next() % 13 == 0) x[k] = kInf;
    }
    const PointColumns area{x.data(), y.data(), z.data(), n};
    auto run = [&](bool avx2, std::vector<float>(&out)[4]) {
      for (std::vector<float>& column : out) column.assign(n + detail::kScreenOverhang, -7.f);
      const detail::Candidates candidates{out[0].data(), out[1].data(), out[2].data(),
                                          out[3].data()};
      const std::size_t kept =
          avx2 ? detail::screen_candidates_avx2(screen, area, candidates)
               : detail::screen_candidates_portable(screen, area, 0, 0, candidates);
      for (std::vector<float>& column : out) column.resize(kept);
    };
    std::vector<float> vector[4], portable[4];
    run(true, vector);
    run(false, portable);
    std::size_t expected = 0;
    for (std::size_t k = 0; k < n; ++k)
      expected += screen.keeps(x[k] * x[k] + y[k] * y[k], screen.height(x[k], y[k], z[k]));
    ASSERT_EQ(portable[0].size(), expected) << "n " << n;
    for (int c = 0; c < 4; ++c) {
      ASSERT_EQ(vector[c].size(), portable[c].size()) << "n " << n;
      for (std::size_t k = 0; k < vector[c].size(); ++k)
        EXPECT_TRUE(same_bits(vector[c][k], portable[c][k]))
            << "n " << n << " column " << c << " candidate " << k;
    }
  }
}

TEST(Kernels, CellBitsAvx2GivesThePortableBits) {
  Avx2Default restore;
  Random random{2718};
  const float threshold = 0.2f;
  for (const std::size_t n : kLengths) {
    // Cells as slope following fills them: empty (lowest +inf, highest -inf), labelled ground
    // (highest +inf), spans within the threshold, on it and beyond it.
    std::vector<float> low(n), top(n);
    for (std::size_t c = 0; c < n; ++c) {
      low[c] = random.uniform(-3.f, 1.f);
      switch (random.next() % 5) {
        case 0:
          low[c] = kInf, top[c] = -kInf;
          break;
        case 1:
          top[c] = kInf;
          break;
        case 2:
          top[c] = low[c] + threshold;
          break;
        default:
          top[c] = low[c] + random.uniform(0.f, 2.f * threshold);
      }
    }
    const std::size_t bytes = n / 8 + 1;
    std::vector<std::uint8_t> expected(3 * bytes, 0);
    for (std::size_t c = 0; c < n; ++c) {
      const bool returns = low[c] != kInf;
      expected[c / 8] |= static_cast<std::uint8_t>(returns << (c % 8));
      expected[bytes + c / 8] |=
          static_cast<std::uint8_t>((returns && top[c] - low[c] <= threshold) << (c % 8));
      expected[2 * bytes + c / 8] |= static_cast<std::uint8_t>((top[c] == kInf) << (c % 8));
    }
    for (const bool avx2 : {true, false}) {
      if (detail::use_avx2_kernels(avx2) != avx2) continue;  // no AVX2 here
      std::vector<std::uint8_t> bits(3 * bytes, 0);
      // As slope following lays the cells out: lowest z and minus highest z side by side.
      std::vector<float> low_top(2 * n);
      for (std::size_t c = 0; c < n; ++c) low_top[2 * c] = low[c], low_top[2 * c + 1] = -top[c];
      detail::cell_bits(low_top.data(), n, threshold, bits.data(), bits.data() + bytes,
                        bits.data() + 2 * bytes);
      // Bytes wholly past the last cell are not written.
      const std::size_t written = (n + 7) / 8;
      for (int set = 0; set < 3; ++set)
        for (std::size_t b = 0; b < written; ++b)
          EXPECT_EQ(bits[set * bytes + b], expected[set * bytes + b])
              << "n " << n << " set " << set << " byte " << b << (avx2 ? ", AVX2" : ", portable");
    }
  }
}

// select_entries() against a plain loop, with the AVX2 kernel and without, on lengths around the
// vector width, labels of every byte value (any non-zero is ground), arbitrary entry values and
// no list (entries 0..n-1).
TEST(Kernels, SelectEntriesMatchesAPlainLoopWithAndWithoutAvx2) {
  Random random{12345u};
  auto next = [&] { return random.next(); };
  for (const std::size_t n : {0u, 1u, 7u, 8u, 9u, 15u, 16u, 17u, 255u, 1000u}) {
    std::vector<std::int32_t> entries(n);
    std::vector<std::uint8_t> labels(n);
    for (std::size_t e = 0; e < n; ++e) {
      entries[e] = static_cast<std::int32_t>(next());
      labels[e] = next() % 3 == 0 ? 0 : static_cast<std::uint8_t>(next() >> 24);
    }
    for (const bool ground : {true, false}) {
      std::vector<std::int32_t> expected;
      for (std::size_t e = 0; e < n; ++e)
        if ((labels[e] != 0) == ground) expected.push_back(entries[e]);
      for (const bool avx2 : {true, false}) {
        if (detail::use_avx2_kernels(avx2) != avx2) continue;  // no AVX2 here
        std::vector<std::int32_t> out(n + detail::kSelectOverhang, -1);
        const std::size_t count =
            detail::select_entries(entries.data(), labels.data(), n, ground, out.data());
        out.resize(count);
        EXPECT_EQ(out, expected) << "n " << n << (ground ? " ground" : " non-ground")
                                 << (avx2 ? ", AVX2" : ", portable");
        // Without a list, the entries are 0..n-1.
        std::vector<std::int32_t> positions(n + detail::kSelectOverhang, -1);
        positions.resize(
            detail::select_entries(nullptr, labels.data(), n, ground, positions.data()));
        std::vector<std::int32_t> expected_positions;
        for (std::size_t e = 0; e < n; ++e)
          if ((labels[e] != 0) == ground)
            expected_positions.push_back(static_cast<std::int32_t>(e));
        EXPECT_EQ(positions, expected_positions) << "n " << n << ", no list";
      }
      detail::use_avx2_kernels(true);
    }
  }
}

// count_nonzero() against a plain count, with the AVX2 kernel and without, on lengths around its
// 32 labels per step and labels of any non-zero value.
TEST(Kernels, CountNonzeroMatchesAPlainCountWithAndWithoutAvx2) {
  Random random{777u};
  auto next = [&] { return random.next(); };
  for (const std::size_t n : {0u, 1u, 31u, 32u, 33u, 63u, 64u, 65u, 1000u, 70001u}) {
    std::vector<std::uint8_t> labels(n);
    std::size_t expected = 0;
    for (std::size_t e = 0; e < n; ++e) {
      labels[e] = next() % 3 == 0 ? 0 : static_cast<std::uint8_t>(next() >> 24 | 1);
      expected += labels[e] != 0;
    }
    for (const bool avx2 : {true, false}) {
      if (detail::use_avx2_kernels(avx2) != avx2) continue;  // no AVX2 here
      EXPECT_EQ(detail::count_nonzero(labels.data(), n), expected)
          << "n " << n << (avx2 ? ", AVX2" : ", portable");
    }
    detail::use_avx2_kernels(true);
  }
}

}  // namespace
}  // namespace plane_ground
