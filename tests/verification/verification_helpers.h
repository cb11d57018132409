#pragma once
// Small helpers shared by the verification tests (no test logic here).
#include <cmath>
#include <numbers>
#include <string>

#include <omp.h>

#include "engine/Simulation.h"

namespace dembreak::verification {

inline double ball_mass(double radius, double density) {
  return density * (4.0 / 3.0) * std::numbers::pi * radius * radius * radius;
}

/// Six walls on the faces of the box [lo, hi], normals pointing inwards.
inline void add_box_walls(Simulation& sim, const Vec3& lo, const Vec3& hi, double friction = 0.0) {
  const char* names[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
  for (int k = 0; k < 3; ++k) {
    Vec3 n{};
    n[k] = 1.0;
    sim.walls.emplace_back(names[k][0], lo, n);
    sim.walls.back().friction = friction;
    sim.walls.emplace_back(names[k][1], hi, -n);
    sim.walls.back().friction = friction;
  }
}

/// Runs a scope on one OpenMP thread. For one- or two-ball models the per-cycle parallel regions
/// cost far more than the work, and on a loaded machine the barriers dominate the test's runtime.
/// Results do not depend on the thread count (fixed-order reductions), only the speed does.
class SingleThread {
 public:
  SingleThread() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(saved_); }
  SingleThread(const SingleThread&) = delete;
  SingleThread& operator=(const SingleThread&) = delete;

 private:
  int saved_;
};

inline Vec3 unit(const Vec3& v) { return v / norm(v); }

}  // namespace dembreak::verification
