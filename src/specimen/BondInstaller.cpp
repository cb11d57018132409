#include "specimen/BondInstaller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dembreak {

BondInstallReport install_bonds(Simulation& sim, const BondSettings& s, Random& rng) {
  // The candidate list must be current; it holds every pair within the skin.
  sim.request_rebuild();
  sim.refresh_neighbors();
  const auto& p = sim.particles;
  const auto& cs = sim.contacts;
  struct Candidate {
    std::uint64_t key;
    std::uint32_t i, j;  // A, B slots
    Vec3 n;
  };
  std::vector<Candidate> eligible;
  const double tol = s.gap_tolerance >= 0.0 ? s.gap_tolerance : 0.0;
  for (std::size_t c = 0; c < cs.size(); ++c) {
    if (cs.bond[c] >= 0) continue;
    const std::uint32_t i = cs.a[c], j = cs.b[c];
    Vec3 d = p.position[j] - p.position[i];
    sim.domain.minimum_image(d);
    const double dist = norm(d);
    const double gap = dist - (p.radius[i] + p.radius[j]);
    if (gap > tol) continue;
    eligible.push_back({pair_key(p.id[i], p.id[j]), i, j, d / dist});
  }
  // Order by ids, so that the choice does not depend on the slot order.
  std::sort(eligible.begin(), eligible.end(), [](const Candidate& l, const Candidate& r) { return l.key < r.key; });
  std::size_t count = eligible.size();
  if (s.gap_tolerance < 0.0) {
    count = static_cast<std::size_t>(std::llround(s.fraction * static_cast<double>(eligible.size())));
    // Partial Fisher–Yates: the first `count` entries become a uniform random subset.
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t pick = k + static_cast<std::size_t>(rng.index(eligible.size() - k));
      std::swap(eligible[k], eligible[pick]);
    }
    std::sort(eligible.begin(), eligible.begin() + static_cast<std::ptrdiff_t>(count),
              [](const Candidate& l, const Candidate& r) { return l.key < r.key; });
  }
  const double tan_phi = std::tan(s.friction_angle_deg * std::numbers::pi / 180.0);
  sim.bonds.moment_factor = s.moment_factor;
  for (std::size_t k = 0; k < count; ++k) {
    const Candidate& e = eligible[k];
    ParallelBond b;
    b.id_a = p.id[e.i];
    b.id_b = p.id[e.j];
    b.radius_multiplier = s.radius_multiplier.draw(rng);
    b.radius = b.radius_multiplier * std::min(p.radius[e.i], p.radius[e.j]);  // R̄ = λ̄ min(R_A, R_B)
    b.kn = s.cement_modulus / (p.radius[e.i] + p.radius[e.j]);                // k̄_n = Ē_c/(R_A + R_B)
    b.ks = b.kn / s.kn_over_ks;
    b.tensile_strength = s.tensile_strength.draw(rng);
    b.cohesion = s.cohesion.draw(rng);
    b.tan_friction = tan_phi;
    b.normal = e.n;
    sim.bonds.push_back(b);
  }
  sim.attach_bonds();
  return {eligible.size(), count};
}

}  // namespace dembreak
