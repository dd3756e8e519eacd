// Time against scan size: the plane-fitting core and filter on simulated urban_flat scans of ~30k
// to ~2M points, each beside its streaming floor, so a linear method shows a constant ratio.
#include "bench_support.h"

namespace plane_ground::bench {

void register_scaling_benchmarks() {
  for (const Input& input : simulated_inputs()) {
    register_floor(input);
    register_planefit_benchmarks(input);
  }
}

}  // namespace plane_ground::bench
