// plane_ground::sim from the installed package, alone: a simulated scan of the first scenario.
// Exit 0 when it has points and some are labelled ground; 1 otherwise.
#include <cstdio>

#include <plane_ground/sim/simulator.h>

int main() {
  namespace sim = plane_ground::sim;
  const sim::Scan scan = sim::simulate(sim::scenario(sim::scenario_names().front()), 1);
  std::size_t ground = 0;
  for (const auto label : scan.labels) ground += sim::is_ground_label(label);
  std::printf("plane_ground::sim consumer: %zu points, %zu of them ground\n", scan.size(), ground);
  return scan.size() > 0 && ground > 0 ? 0 : 1;
}
