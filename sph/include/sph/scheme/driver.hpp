#pragma once
/// Advancing a Simulation to an end time with observers at fixed intervals of simulated time.
/// No I/O here: `sph run` adds snapshot, checkpoint and CSV observers; verification cases add probes.
#include <sph/scheme/simulation.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace sph {

template <int Dim>
struct Observer {
  Real every = 0.0;                                     ///< interval of simulated time (0: every step)
  std::function<void(const Simulation<Dim>&)> call;
  Real next = 0.0;                                      ///< next time it is due (set by run_until)
};

struct ProgressInfo {
  Real time = 0.0, end_time = 0.0;
  std::int64_t step = 0;
  double steps_per_second = 0.0;
  double eta_seconds = 0.0;
};

/// Step until `end_time` (the last step may overshoot by less than dt). Observers run at t = 0 (when
/// `at_start`) and whenever the time passes a multiple of their interval. `progress` is called about
/// every `progress_seconds` of wall time.
template <int Dim>
void run_until(Simulation<Dim>& sim, Real end_time, std::vector<Observer<Dim>>& observers,
               const std::function<void(const ProgressInfo&)>& progress = {}, bool at_start = true,
               double progress_seconds = 2.0) {
  using clock = std::chrono::steady_clock;
  for (auto& o : observers) {
    o.next = o.every > 0.0 ? o.every * std::floor(sim.time() / o.every + 1e-9) : sim.time();
    if (at_start && o.next <= sim.time() + 1e-12) {
      o.call(sim);
      o.next += o.every;
    } else if (o.next <= sim.time() + 1e-12) {
      o.next += o.every;
    }
  }
  const auto t0 = clock::now();
  auto last = t0;
  const std::int64_t step0 = sim.step_count();
  const Real time0 = sim.time();
  while (sim.time() < end_time - 1e-12 * end_time) {
    sim.step();
    for (auto& o : observers) {
      if (o.every <= 0.0 || sim.time() >= o.next - 1e-12) {
        o.call(sim);
        if (o.every > 0.0)
          while (o.next <= sim.time() + 1e-12) o.next += o.every;
      }
    }
    const auto now = clock::now();
    if (progress && std::chrono::duration<double>(now - last).count() >= progress_seconds) {
      last = now;
      ProgressInfo p;
      p.time = sim.time();
      p.end_time = end_time;
      p.step = sim.step_count();
      const double wall = std::chrono::duration<double>(now - t0).count();
      p.steps_per_second = static_cast<double>(sim.step_count() - step0) / wall;
      const double rate = (sim.time() - time0) / wall;  // simulated seconds per wall second
      p.eta_seconds = rate > 0.0 ? (end_time - sim.time()) / rate : 0.0;
      progress(p);
    }
  }
}

}  // namespace sph
