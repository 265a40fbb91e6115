// scripts/bench wavefront: wavefront time on free and cluttered grids of 1000^2 and 2000^2 cells,
// one source in the middle. Best of 5 (CPU time of this single-threaded process, so other load on
// the machine inflates it little).
//   best_ms: ComputeWavefront with its defaults (parents and order recorded, fresh buffers), the
//            figure earlier versions of this benchmark reported;
//   distance_map_ms: a reused Wavefront, costs and labels only (what the strategies run);
//   with_parents_ms: a reused Wavefront, parents too (the planner's fallback);
//   set_grid_ms: Wavefront::setGrid (once per costmap, shared by all waves on it).
#include <algorithm>
#include <cstdio>
#include <random>

#include "bench_machine.h"
#include "coop_explore/common/wavefront.h"

using namespace coop_explore;

namespace {

using bench::CpuMs;

template <typename F>
double BestMs(F&& f) {
  double best = 1e18;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = CpuMs();
    f();
    best = std::min(best, CpuMs() - t0);
  }
  return best;
}

}  // namespace

int main() {
  std::printf("{\"benchmark\": \"wavefront\", \"machine\": {\"cpu\": \"%s\", \"load_1min\": %.2f, "
              "\"timing\": \"best of 5, process CPU time, one core\"}, \"results\": [",
              bench::CpuModel().c_str(), bench::LoadAverage1Min());
  bool first = true;
  for (int side : {1000, 2000}) {
    for (bool cluttered : {false, true}) {
      GridGeometry g;
      g.width = g.height = side;
      std::vector<uint16_t> penalty(g.size(), 0);
      std::mt19937 rng(1);
      if (cluttered)
        for (auto& p : penalty) p = rng() % 10 == 0 ? kBlocked : static_cast<uint16_t>(rng() % 50);
      const int source = g.index(side / 2, side / 2);
      penalty[source] = 0;
      size_t settled = 0;
      const double best_ms = BestMs([&] {
        const WavefrontResult r = ComputeWavefront(g, penalty, {{source, 0, 0}});
        settled = r.order.size();
      });
      Wavefront wavefront;
      const double set_grid_ms = BestMs([&] { wavefront.setGrid(g, penalty); });
      WavefrontResult r;
      WavefrontOptions lean;
      lean.record_parents = false;
      lean.record_order = false;
      const double distance_ms = BestMs([&] { wavefront.compute({{source, 0, 0}}, lean, &r); });
      WavefrontOptions parents = lean;
      parents.record_parents = true;
      const double parents_ms = BestMs([&] { wavefront.compute({{source, 0, 0}}, parents, &r); });
      if (settled == 0 || !r.reached(source)) return 1;
      std::printf("%s{\"cells\": %d, \"cluttered\": %s, \"settled\": %zu, \"best_ms\": %.2f, "
                  "\"distance_map_ms\": %.2f, \"distance_map_ns_per_settled_cell\": %.1f, "
                  "\"with_parents_ms\": %.2f, \"set_grid_ms\": %.2f}",
                  first ? "" : ", ", side * side, cluttered ? "true" : "false", settled, best_ms,
                  distance_ms, distance_ms * 1e6 / static_cast<double>(settled), parents_ms,
                  set_grid_ms);
      first = false;
    }
  }
  std::printf("]}\n");
  return 0;
}
