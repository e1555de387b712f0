// SPDX-License-Identifier: GPL-3.0-or-later
// Handoff clustering benchmark (docs/performance.md): friends-of-friends of N
// particles on a jittered cubic lattice in a sphere (linking length 1.5 h,
// h = 1.3 spacing), 20 % of them fully damaged; time of cluster() and peak
// memory per particle beyond the particle data.
//
//   rubble_handoff_bench [--n 1e5,1e6] [--threads 1,2]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "bench_args.hpp"
#include "rubble/handoff/handoff.hpp"

using namespace rubble;

int main(int argc, char** argv) {
  std::vector<double> ns = {1e5, 1e6}, threads = {1, 2};
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--n") ns = bench::number_list(argv[a + 1]);
    else if (k == "--threads") threads = bench::number_list(argv[a + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--n LIST] [--threads LIST]\n", argv[0]);
      return 2;
    }
  }
  std::printf("%10s %8s %10s %10s %14s\n", "N", "threads", "seconds", "fragments", "peak B/particle");
  for (double nd : ns) {
    handoff::Particles p;
    const auto n = static_cast<std::size_t>(nd);
    const int side = static_cast<int>(std::ceil(std::cbrt(nd * 6 / M_PI)));
    auto r = RandomStreams(1).stream("handoff-bench");
    for (int i = 0; i < side && p.size() < n; ++i)
      for (int j = 0; j < side && p.size() < n; ++j)
        for (int k = 0; k < side && p.size() < n; ++k) {
          const double x = i - side / 2.0, y = j - side / 2.0, z = k - side / 2.0;
          if (x * x + y * y + z * z > side * side / 4.0) continue;
          for (double c : {x + 0.2 * r.uniform(-1, 1), y + 0.2 * r.uniform(-1, 1), z + 0.2 * r.uniform(-1, 1)})
            p.x.push_back(c);
          for (int d = 0; d < 3; ++d) p.v.push_back(0.0);
          p.m.push_back(1.0), p.rho.push_back(1.0), p.h.push_back(1.3);
          p.damage.push_back(r.uniform() < 0.2 ? 1.0 : 0.0);
          p.id.push_back(static_cast<std::int64_t>(p.id.size()));
          p.material.push_back(0), p.body.push_back(0);
        }
    const double base = bench::peak_rss_bytes();
    for (double th : threads) {
      omp_set_num_threads(static_cast<int>(th));
      std::size_t count = 0;
      const auto t0 = std::chrono::steady_clock::now();
      handoff::cluster(p, handoff::ClusterSettings{}, count);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%10zu %8d %10.3f %10zu %14.0f\n", p.size(), static_cast<int>(th), s, count,
                  (bench::peak_rss_bytes() - base) / static_cast<double>(p.size()));
    }
  }
  return 0;
}
