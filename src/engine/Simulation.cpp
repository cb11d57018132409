#include "engine/Simulation.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>

#include "core/Error.h"
#include "core/Parallel.h"
#include "drilling/Drilling.h"
#include "engine/ForceLoop.h"
#include "neighbor/NeighborGrid.h"

namespace dembreak {

namespace {
// Fixed-size chunks make reductions independent of the thread count.
constexpr std::size_t reduction_chunk = 4096;

template <class F>
double chunked_sum(std::size_t n, F&& term) {
  const std::size_t chunks = (n + reduction_chunk - 1) / reduction_chunk;
  std::vector<double> partial(chunks, 0.0);
#pragma omp parallel for schedule(static) if (n > parallel_min_items)
  for (std::size_t c = 0; c < chunks; ++c) {
    double s = 0.0;
    const std::size_t end = std::min(n, (c + 1) * reduction_chunk);
    for (std::size_t i = c * reduction_chunk; i < end; ++i) s += term(i);
    partial[c] = s;
  }
  double total = 0.0;
  for (double s : partial) total += s;
  return total;
}
}  // namespace

double Simulation::skin() const {
  if (neighbor.skin > 0.0) return neighbor.skin;
  if (particles.empty()) return 0.0;
  return 0.5 * *std::min_element(particles.radius.begin(), particles.radius.end());
}

void Simulation::set_density_scale(double f) {
  integration.density_scale = f;
  particles.update_all_masses(f);
}

bool Simulation::needs_rebuild() const {
  if (rebuild_requested_ || ref_position_.size() != particles.size()) return true;
  double wall_move = 0.0;
  for (const auto& w : walls) wall_move = std::max(wall_move, w.displacement_since_rebuild);
  // A pair closes by at most the two balls' motions plus the affine change of its branch vector;
  // a ball–wall gap by the ball's motion plus the wall's.
  const double affine = affine_strain_since_rebuild_ * (2.0 * rmax_at_rebuild_ + skin_at_rebuild_);
  return max_move_since_rebuild_ + wall_move + affine > 0.5 * skin_at_rebuild_;
}

void Simulation::stash_histories() {
  contacts.stash_history(particles.id);
  wall_stash_.assign(walls.size(), {});
  for (std::size_t w = 0; w < walls.size(); ++w) {
    auto& stash = wall_stash_[w];
    for (const auto& c : walls[w].contacts)
      if (c.history.state & bits(ContactState::touching)) stash.emplace_back(particles.id[c.slot], c);
    std::sort(stash.begin(), stash.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  }
}

void Simulation::install_neighbors() {
  const std::size_t n = particles.size();
  // Wrap periodic coordinates into the cell; the cell list and minimum image rely on it.
  for (int k = 0; k < 3; ++k) {
    if (!domain.periodic[k]) continue;
    const double lo = domain.lo[k], len = domain.hi[k] - domain.lo[k];
    for (auto& x : particles.position) {
      if (x[k] < lo || x[k] >= lo + len) x[k] -= len * std::floor((x[k] - lo) / len);
    }
  }
  const double s = skin();
  skin_at_rebuild_ = s;
  rmax_at_rebuild_ = n ? *std::max_element(particles.radius.begin(), particles.radius.end()) : 0.0;
  rmin_at_rebuild_ = n ? *std::min_element(particles.radius.begin(), particles.radius.end()) : 0.0;
  std::vector<SlotPair> pairs = find_candidate_pairs(particles.position, particles.radius, domain, s);
  const auto bond_keys = bonds.intact_keys();
  if (!bond_keys.empty()) {
    // A bonded pair stays linked however far it separates (docs/model.md §2.3): add the intact
    // bonds that the distance search did not find, then restore the owner grouping.
    std::vector<std::uint8_t> found(bond_keys.size(), 0);
    for (const auto& [i, j] : pairs) {
      const std::uint64_t key = pair_key(particles.id[i], particles.id[j]);
      auto it = std::lower_bound(bond_keys.begin(), bond_keys.end(), std::make_pair(key, std::uint32_t{0}));
      if (it != bond_keys.end() && it->first == key) found[static_cast<std::size_t>(it - bond_keys.begin())] = 1;
    }
    const auto slot = slot_of_id();
    bool appended = false;
    for (std::size_t k = 0; k < bond_keys.size(); ++k) {
      if (found[k]) continue;
      const std::uint32_t bk = bond_keys[k].second;
      const std::uint32_t sa = slot[bonds.id_a[bk]], sb = slot[bonds.id_b[bk]];
      pairs.emplace_back(std::min(sa, sb), std::max(sa, sb));
      appended = true;
    }
    if (appended)
      std::stable_sort(pairs.begin(), pairs.end(),
                       [](const SlotPair& l, const SlotPair& r) { return l.first < r.first; });
  }
  contacts.install_pairs(std::move(pairs), particles.id, n);
  if (!bond_keys.empty()) {
#pragma omp parallel for schedule(static) if (contacts.size() > parallel_min_items)
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const std::uint64_t key = pair_key(particles.id[contacts.a[c]], particles.id[contacts.b[c]]);
      auto it = std::lower_bound(bond_keys.begin(), bond_keys.end(), std::make_pair(key, std::uint32_t{0}));
      if (it != bond_keys.end() && it->first == key) contacts.bond[c] = static_cast<std::int32_t>(it->second);
    }
    // Store the intact bonds in contact order, so the force loop reads them sequentially.
    std::vector<std::uint32_t> order;
    order.reserve(bonds.size());
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (contacts.bond[c] < 0) continue;
      order.push_back(static_cast<std::uint32_t>(contacts.bond[c]));
      contacts.bond[c] = static_cast<std::int32_t>(order.size() - 1);
    }
    for (std::uint32_t k = 0; k < bonds.size(); ++k)
      if (bonds.state[k] != BondState::intact) order.push_back(k);
    bonds.permute(order);
  }

  wall_stash_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    auto& wall = walls[w];
    const auto& stash = wall_stash_[w];
    wall.contacts.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      if (wall.distance(particles.position[i]) < particles.radius[i] + s) {
        WallContact c;
        c.slot = i;
        auto it = std::lower_bound(stash.begin(), stash.end(), particles.id[i],
                                   [](const auto& e, std::uint64_t k) { return e.first < k; });
        if (it != stash.end() && it->first == particles.id[i]) {
          c = it->second;
          c.slot = i;
        }
        wall.contacts.push_back(c);
      }
    }
    wall.displacement_since_rebuild = 0.0;
  }
  wall_stash_.clear();
  ref_position_ = particles.position;
  ref_radius_ = particles.radius;
  affine_strain_since_rebuild_ = 0.0;
  max_move_since_rebuild_ = 0.0;
  rebuild_requested_ = false;
  ++counters.rebuilds;
}

void Simulation::rebuild(bool resort) {
  stash_histories();
  if (resort && particles.size() > 1) {
    const double rmax = *std::max_element(particles.radius.begin(), particles.radius.end());
    const auto order = morton_order(particles.position, 2.0 * rmax + skin());
    particles.permute(order);
    last_sort_step_ = step;
    ++counters.sorts;
  }
  install_neighbors();
}

void Simulation::remove_particles(std::span<const std::uint8_t> remove) {
  stash_histories();
  delete_grains(particles, bonds, remove);
  install_neighbors();
}

namespace {

using force_loop::BondColumns;
using force_loop::BondScratch;
using force_loop::chunk_contacts;
using force_loop::ChunkScratch;

struct ForceLoopInput {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* r;
  const double* mu;
  const double* sf;
  const std::uint32_t* ca;
  const std::uint32_t* cb;
  Vec3* shear;
  Vec3* out_f;
  Vec3 grad;         ///< affine velocity gradient of a strained periodic cell
  Vec3 period;       ///< cell length on periodic axes, 0 on the others
  Vec3 half_period;  ///< half the cell length on periodic axes, +∞ on the others
  double h;
  double mu_uniform;  ///< every ball's μ, when they are all equal (UniformFriction)
  double sf_uniform;  ///< every ball's stiffness factor, when they are all equal (UniformStiffness)
};

/// Whether every value equals the first bit for bit (so that reading the first for any ball
/// gives the same results, signed zeros included).
bool uniform_values(const std::vector<double>& v) {
  if (v.empty()) return true;
  const auto first = std::bit_cast<std::uint64_t>(v[0]);
  std::uint64_t differ = 0;
  for (const double x : v) differ |= std::bit_cast<std::uint64_t>(x) ^ first;
  return differ == 0;
}

/// The crushing test of docs/model.md §6.1 on contacts [c0, c1) of a chunk: appends (slot, F·n) for
/// each end whose crushing force σ_crush D² (`threshold`) the compressive normal force reaches.
/// A vector pass flags the contacts, a scalar pass takes the (rare) flagged ones.
void crushing_candidates(ChunkScratch& s, std::uint32_t c0, std::uint32_t c1, const double* threshold,
                         std::vector<CrushingModel::Candidate>& hits) {
  std::int64_t* flags = s.crushes;
  const std::int64_t nk = c1 - c0;
  std::int64_t any = 0;
#pragma GCC ivdep
  for (std::int64_t k = 0; k < nk; ++k) {
    const double ti = threshold[s.ia[k]], tj = threshold[s.ib[k]];
    const double fc = s.fn[k];
    flags[k] = static_cast<std::int64_t>((fc > 0.0) & (fc >= (ti < tj ? ti : tj)));
    any |= flags[k];
  }
  if (!any) return;
  for (std::int64_t k = 0; k < nk; ++k) {
    if (!flags[k]) continue;
    const auto i = static_cast<std::uint32_t>(s.ia[k]), j = static_cast<std::uint32_t>(s.ib[k]);
    if (s.fn[k] >= threshold[i]) hits.push_back({i, s.fn[k]});
    if (s.fn[k] >= threshold[j]) hits.push_back({j, s.fn[k]});
  }
}

/// Minimum image of one component (Domain::wrap, as selects): `half` = +∞ leaves it alone.
inline double wrap_select(double d, double len, double half) {
  return d > half ? d - len : (d < -half ? d + len : d);
}

/// The contact law (contact/ContactLaw.h) of contacts [c0, c1): updates their history, writes F
/// (force on B) to out_f and the moments on A and B to the scratch. Open contacts get zero
/// force and history. Every lane does the same arithmetic, so results do not depend on where a
/// contact falls in a vector. Kept out of line: inlined into the block loop, the 50k-ball bench
/// ran 12 % slower (17.9 against 20.4 M particle-steps/s on 2 threads). The law is bound by its
/// gathered loads: where every ball has the same μ (UniformFriction) or the same positive stiffness
/// factor (UniformStiffness: no grain crushed or softened) it reads the one value instead of
/// gathering two per contact, which cut the law's time by about a fifth for both (perf, 50k balls).
/// Every instantiation must stay vectorised (docs/performance.md: `-fdump-tree-vect-details`).
template <bool Periodic, bool Bonded, bool UniformFriction, bool UniformStiffness, class Law>
[[gnu::noinline]] void ball_contacts(const ForceLoopInput& in, const Law& law, std::uint32_t c0, std::uint32_t c1, ChunkScratch& s) {
  const Vec3* x = in.x;
  const Vec3* v = in.v;
  const Vec3* w = in.w;
  const double* r = in.r;
  const double* mu = in.mu;
  const double* sf = in.sf;
  const std::uint32_t* ca = in.ca;
  const std::uint32_t* cb = in.cb;
  Vec3* shear = in.shear;
  Vec3* out_f = in.out_f;
  const Vec3 grad = in.grad, period = in.period, half = in.half_period;
  const double h = in.h, mu_uniform = in.mu_uniform, sf_uniform = in.sf_uniform;
  const std::int64_t nk = c1 - c0;
  for (std::int64_t k = 0; k < nk; ++k) {
    s.ia[k] = ca[c0 + k];
    s.ib[k] = cb[c0 + k];
  }
#pragma GCC ivdep
  for (std::int64_t k = 0; k < nk; ++k) {
    const std::int64_t c = c0 + k;
    const std::int64_t i = s.ia[k], j = s.ib[k];
    Vec3 d = x[j] - x[i];
    if constexpr (Periodic) {
      d.x = wrap_select(d.x, period.x, half.x);
      d.y = wrap_select(d.y, period.y, half.y);
      d.z = wrap_select(d.z, period.z, half.z);
    }
    // Kinematics of docs/model.md §0.3 (A = i, B = j by id, n from A to B).
    const double ri = r[i], rj = r[j];
    const double dist = std::sqrt(norm2(d));
    const Vec3 n = d * (1.0 / dist);
    const double overlap = ri + rj - dist;
    const double arm_a = ri - 0.5 * overlap, arm_b = rj - 0.5 * overlap;
    const Vec3 wi = w[i], wj = w[j];
    Vec3 vrel = (v[j] + cross(wj, -arm_b * n)) - (v[i] + cross(wi, arm_a * n));
    if constexpr (Periodic) vrel += hadamard(grad, d);
    const double vn = dot(vrel, n);
    const Vec3 vs = vrel - vn * n;
    const double spin = 0.5 * dot(wi + wj, n) * h;
    // A uniform factor is made to vary per lane (0·R = +0 exactly, R > 0; s > 0, so s + 0·R is s bit
    // for bit): the laws' series factor selects on it, and GCC 12 vectorises no select of a loop
    // invariant under a lane mask, which left the loop scalar for every law but pfc4.
    const double sa = UniformStiffness ? sf_uniform + 0.0 * ri : sf[i];
    const double sb = UniformStiffness ? sf_uniform + 0.0 * rj : sf[j];
    const double friction = UniformFriction ? mu_uniform : std::min(mu[i], mu[j]);
    const ContactForce cf =
        ball_ball_contact(law, BallBallKinematics{ri, rj, sa, sb, overlap, n, vs, spin, friction}, shear[c], h);
    const Vec3 fs = cf.fs;
    // Component stores: an aggregate store goes through memory and stops vectorisation.
    shear[c].x = fs.x;
    shear[c].y = fs.y;
    shear[c].z = fs.z;
    s.fn[k] = cf.fn;
    s.state[k] = cf.touching ? (cf.slides ? std::int64_t{bits(ContactState::touching) | bits(ContactState::sliding)}
                                          : std::int64_t{bits(ContactState::touching)})
                             : std::int64_t{0};
    const Vec3 f = select(cf.touching, cf.fn * n + fs, Vec3{});
    out_f[c].x = f.x;
    out_f[c].y = f.y;
    out_f[c].z = f.z;
    // Moments about the centres: (x_c − x_A) × (−F) on A, (x_c − x_B) × F on B.
    const Vec3 nxfs = cross(n, fs);
    s.tax[k] = -arm_a * nxfs.x;
    s.tay[k] = -arm_a * nxfs.y;
    s.taz[k] = -arm_a * nxfs.z;
    s.tbx[k] = -arm_b * nxfs.x;
    s.tby[k] = -arm_b * nxfs.y;
    s.tbz[k] = -arm_b * nxfs.z;
    if constexpr (Bonded) {
      s.nx[k] = n.x;
      s.ny[k] = n.y;
      s.nz[k] = n.z;
      s.vsx[k] = vs.x;
      s.vsy[k] = vs.y;
      s.vsz[k] = vs.z;
      s.vn[k] = vn;
      s.spin[k] = spin;
      s.arm_a[k] = arm_a;
      s.arm_b[k] = arm_b;
      s.dwx[k] = wj.x - wi.x;
      s.dwy[k] = wj.y - wi.y;
      s.dwz[k] = wj.z - wi.z;
    }
  }
}

}  // namespace

const double* Simulation::contact_radii(std::vector<double>& scratch) const {
  const auto& f = particles.contact_radius_factor;
  if (std::all_of(f.begin(), f.end(), [](double v) { return v == 1.0; })) return particles.radius.data();
  scratch.resize(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) scratch[i] = particles.radius[i] * f[i];
  return scratch.data();
}

template <bool Periodic, bool Bonded, class Law>
void Simulation::compute_ball_forces_impl(const Law& law, const double* contact_radius) {
  const std::size_t np = particles.size();
  ForceLoopInput in{};
  in.x = particles.position.data();
  in.v = particles.velocity.data();
  in.w = particles.angular_velocity.data();
  in.r = contact_radius;
  in.mu = particles.friction.data();
  in.sf = particles.stiffness_factor.data();
  in.ca = contacts.a.data();
  in.cb = contacts.b.data();
  in.shear = contacts.shear_force.data();
  in.out_f = contacts.force_on_b.data();
  in.grad = domain.velocity_gradient();
  in.h = dt;
  const bool uniform_mu = uniform_values(particles.friction);
  const bool uniform_sf = uniform_values(particles.stiffness_factor) && np > 0 && particles.stiffness_factor[0] > 0.0;
  in.mu_uniform = np > 0 ? particles.friction[0] : 0.0;
  in.sf_uniform = np > 0 ? particles.stiffness_factor[0] : 1.0;
  for (int k = 0; k < 3; ++k) {
    const bool p = Periodic && domain.periodic[k];
    in.period[k] = p ? domain.hi[k] - domain.lo[k] : 0.0;
    in.half_period[k] = p ? 0.5 * (domain.hi[k] - domain.lo[k]) : std::numeric_limits<double>::infinity();
  }
  const Vec3* x = in.x;
  Vec3* force = particles.force.data();
  Vec3* torque = particles.torque.data();
  const std::uint32_t* ca = in.ca;
  const std::uint32_t* owner = contacts.owner_offset.data();
  Vec3* out_f = in.out_f;
  const std::uint32_t* cross_slot = contacts.cross_slot.data();
  Vec3* cross_f = contacts.cross_force.data();
  Vec3* cross_t = contacts.cross_torque.data();
  const double h = dt;
  std::uint8_t* state = contacts.state.data();
  std::int32_t* bond_of = contacts.bond.data();
  [[maybe_unused]] const BondColumns bond_columns{
      bonds.fn.data(),     bonds.fs.data(),     bonds.mt.data(),       bonds.mb.data(),
      bonds.normal.data(), bonds.radius.data(), bonds.kn.data(),       bonds.ks.data(),
      bonds.stiffness_scale.data(), bonds.tensile_strength.data(), bonds.cohesion.data(), bonds.tan_friction.data()};
  const double moment_factor = bonds.moment_factor;
  const bool failure_enabled = bonds.failure_enabled;
  const std::uint64_t step_now = step;
  const double time_now = time;
  const std::uint32_t stage_now = stage_index;
  auto& pending = pending_breaks_;
  pending.clear();

  constexpr std::size_t block = ContactStore::force_block;
  const std::size_t blocks = (np + block - 1) / block;
  // Grain crushing (docs/model.md §6.1): each contact's compressive normal force is tested against
  // σ_crush D² of both its balls here, where it is at hand; CrushingModel::check takes it on.
  const bool crush_check = crushing.settings.enabled;
  const bool crush_with_bonds = crushing.settings.force == CrushForce::total;
  const double* crush_threshold = crush_check ? crushing.begin_cycle(particles, blocks) : nullptr;
#pragma omp parallel if (blocks > 1)
  {
    ChunkScratch scratch;
    [[maybe_unused]] BondScratch bond_scratch;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      const std::size_t lo = blk * block, hi = std::min(np, lo + block);
      std::vector<CrushingModel::Candidate>* crush_hits = crush_check ? &crushing.block_hits(blk) : nullptr;
      for (std::size_t q = lo; q < hi; ++q) {
        force[q] = Vec3{};
        torque[q] = Vec3{};
      }
      const std::uint32_t block_end = owner[hi];
      std::uint32_t chunk_begin = owner[lo], chunk_end = owner[lo];
      for (std::size_t p = lo; p < hi; ++p) {
        Vec3 f_own{}, t_own{};
        for (std::uint32_t c = owner[p]; c < owner[p + 1]; ++c) {
          if (c == chunk_end) {
            chunk_begin = c;
            chunk_end = std::min(block_end, c + chunk_contacts);
            if (uniform_mu && uniform_sf)
              ball_contacts<Periodic, Bonded, true, true>(in, law, chunk_begin, chunk_end, scratch);
            else if (uniform_mu)
              ball_contacts<Periodic, Bonded, true, false>(in, law, chunk_begin, chunk_end, scratch);
            else if (uniform_sf)
              ball_contacts<Periodic, Bonded, false, true>(in, law, chunk_begin, chunk_end, scratch);
            else
              ball_contacts<Periodic, Bonded, false, false>(in, law, chunk_begin, chunk_end, scratch);
            if constexpr (Bonded) {
              // Parallel bonds (docs/model.md §2.3): the chunk's bonded contacts, then one pass over their bonds.
              BondScratch& t = bond_scratch;
              std::int64_t nb = 0;
              for (std::uint32_t b = chunk_begin; b < chunk_end; ++b) {
                const std::int32_t bi = bond_of[b];
                t.k[nb] = b - chunk_begin;
                t.index[nb] = bi;
                nb += bi >= 0 ? 1 : 0;
              }
              if (nb > 0) {
                const std::int64_t first = t.index[0];
                std::int64_t gaps = 0;
                for (std::int64_t m = 0; m < nb; ++m) gaps |= t.index[m] ^ (first + m);
                const std::int64_t failures =
                    gaps == 0 ? force_loop::bond_pass<true>(bond_columns, scratch, t, nb, first, h, moment_factor)
                              : force_loop::bond_pass<false>(bond_columns, scratch, t, nb, first, h, moment_factor);
                for (std::int64_t m = 0; m < nb; ++m) {
                  const std::int64_t k = t.k[m];
                  const std::uint32_t b = chunk_begin + static_cast<std::uint32_t>(k);
                  if (failures != 0 && t.failure[m] != 0 && failure_enabled) {
                    // Fails on the updated state and exerts nothing in this cycle (docs/model.md §3.6).
                    const auto bi = static_cast<std::size_t>(t.index[m]);
                    const auto result = static_cast<BondState>(t.failure[m]);
                    bonds.state[bi] = result;
                    bond_of[b] = -1;
                    const BondStresses st = bond_stresses(bonds.bond(bi), moment_factor);
                    const Vec3 n{scratch.nx[k], scratch.ny[k], scratch.nz[k]};
                    BondBreak e{step_now,        time_now,        stage_now,
                                result,          x[ca[b]] + scratch.arm_a[k] * n,
                                bonds.id_a[bi],  bonds.id_b[bi],  bonds.radius_multiplier[bi],
                                st.sigma_max,    st.tau_max};
#pragma omp critical(dembreak_bond_breaks)
                    pending.push_back(e);
                    continue;
                  }
                  out_f[b] += Vec3{t.fx[m], t.fy[m], t.fz[m]};
                  if (crush_with_bonds) scratch.fn[k] += t.fn[m];  // F_n + F̄_n (docs/model.md §6.1)
                  scratch.tax[k] += t.tax[m];
                  scratch.tay[k] += t.tay[m];
                  scratch.taz[k] += t.taz[m];
                  scratch.tbx[k] += t.tbx[m];
                  scratch.tby[k] += t.tby[m];
                  scratch.tbz[k] += t.tbz[m];
                }
              }
            }
            if (crush_check)
              crushing_candidates(scratch, chunk_begin, chunk_end, crush_threshold, *crush_hits);
          }
          // Branch-free: whether the owner is A or B depends on id order, random in space.
          const std::uint32_t k = c - chunk_begin;
          state[c] = static_cast<std::uint8_t>(scratch.state[k]);
          const Vec3 f = out_f[c];
          const Vec3 ta{scratch.tax[k], scratch.tay[k], scratch.taz[k]};
          const Vec3 tb{scratch.tbx[k], scratch.tby[k], scratch.tbz[k]};
          const bool owner_is_a = scratch.ia[k] == static_cast<std::int64_t>(p);
          const double sign = owner_is_a ? -1.0 : 1.0;
          f_own += sign * f;
          t_own += owner_is_a ? ta : tb;
          const Vec3 t_other = owner_is_a ? tb : ta;
          const std::size_t q = static_cast<std::size_t>(owner_is_a ? scratch.ib[k] : scratch.ia[k]);
          if (q < hi) {
            force[q] -= sign * f;
            torque[q] += t_other;
          } else {
            const std::uint32_t e = cross_slot[c];
            cross_f[e] = -sign * f;
            cross_t[e] = t_other;
          }
        }
        force[p] += f_own;
        torque[p] += t_own;
      }
    }
  }
  if (!pending.empty()) {
    // Threads append in any order; the log is ordered by the pair's ids.
    std::sort(pending.begin(), pending.end(), [](const BondBreak& lhs, const BondBreak& rhs) {
      return pair_key(lhs.id_a, lhs.id_b) < pair_key(rhs.id_a, rhs.id_b);
    });
    bonds.breaks.insert(bonds.breaks.end(), pending.begin(), pending.end());
  }
}

void Simulation::compute_ball_forces(const double* contact_radius) {
  // One instantiation per law and case, so that unbonded and non-periodic models pay for neither.
  const bool periodic = domain.any_periodic(), bonded = !bonds.empty();
  visit_law(contact_law, [&](const auto& law) {
    if (periodic) {
      if (bonded)
        compute_ball_forces_impl<true, true>(law, contact_radius);
      else
        compute_ball_forces_impl<true, false>(law, contact_radius);
    } else {
      if (bonded)
        compute_ball_forces_impl<false, true>(law, contact_radius);
      else
        compute_ball_forces_impl<false, false>(law, contact_radius);
    }
  });
}

void Simulation::compute_wall_forces(const double* contact_radius) {
  visit_law(contact_law, [&](const auto& law) { compute_wall_forces_impl(law, contact_radius); });
}

template <class Law>
void Simulation::compute_wall_forces_impl(const Law& law, const double* contact_radius) {
  const Vec3* x = particles.position.data();
  const Vec3* v = particles.velocity.data();
  const Vec3* w = particles.angular_velocity.data();
  const double* r = contact_radius;
  const double* mu = particles.friction.data();
  const double* sf = particles.stiffness_factor.data();
  const double h = dt;
  std::size_t total = 0;
  for (const auto& wall : walls) total += wall.contacts.size();
#pragma omp parallel if (total > parallel_min_items)
  for (auto& wall : walls) {
    const Wall& geometry = wall;
    const double v_wall = wall.velocity;
    const double mu_w = wall.friction;
    WallContact* cs = wall.contacts.data();
    const std::size_t nc = wall.contacts.size();
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      WallContact& wc = cs[c];
      const std::uint32_t i = wc.slot;
      const double overlap = r[i] - geometry.distance(x[i]);
      if (overlap <= 0.0 || !geometry.within_extent(x[i])) {
        wc.history.state = 0;
        wc.history.shear_force = Vec3{};
        wc.force_on_ball = Vec3{};
        wc.torque_on_ball = Vec3{};
        wc.kn = 0.0;
        wc.fn = 0.0;
        continue;
      }
      // The wall plays the role of A; n points from the wall into the ball (docs/model.md §0.3,
      // §4.1, §4.2), and the wall surface moves at v_w n.
      const Vec3 n = geometry.contact_normal(x[i]);
      const double arm = r[i] - 0.5 * overlap;
      const Vec3 vrel = v[i] + cross(w[i], -arm * n) - v_wall * n;
      const Vec3 vs = vrel - dot(vrel, n) * n;
      const Vec3 spin_dt = (0.5 * dot(w[i], n) * h) * n;
      const bool was_touching = (wc.history.state & bits(ContactState::touching)) != 0;
      const Vec3 n_old = was_touching ? wc.normal : n;
      const ContactForce cf = ball_wall_contact(law, r[i], sf[i], overlap, n_old, n, was_touching, spin_dt, vs * h,
                                                std::min(mu[i], mu_w), wc.history.shear_force);
      wc.normal = n;
      wc.history.state = bits(ContactState::touching) | (cf.slides ? bits(ContactState::sliding) : 0);
      wc.force_on_ball = cf.fn * n + wc.history.shear_force;
      wc.torque_on_ball = -arm * cross(n, wc.history.shear_force);
      wc.kn = cf.kn;
      wc.fn = cf.fn;
    }
  }
  for (auto& wall : walls) {
    // Wall resultants in a fixed order.
    const WallContact* cs = wall.contacts.data();
    const std::size_t nc = wall.contacts.size();
    Vec3 total_force{};
    double fn_sum = 0.0, k_sum = 0.0;
    std::size_t touching = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      total_force -= cs[c].force_on_ball;
      fn_sum += cs[c].fn;
      k_sum += cs[c].kn;
      touching += cs[c].kn > 0.0 ? 1 : 0;
    }
    wall.force = total_force;
    wall.normal_force = fn_sum;
    wall.stiffness = k_sum;
    wall.touching = touching;
  }
}

void Simulation::apply_servo() {
  double v_cap = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    Wall& wall = walls[w];
    if (!wall.servo.active) continue;
    wall.servo.advance_ramp();
    if (wall.servo.max_speed > 0.0) {
      v_cap = wall.servo.max_speed;
    } else {
      // Suggested cap (docs/model.md §4.4): v_max Δt ≤ 1e-3 R_min.
      v_cap = dt > 0.0 ? wall.servo.max_step_fraction * rmin_at_rebuild_ / dt : 0.0;
    }
    const double area = wall_area(w);
    const double stress = area > 0.0 ? wall.normal_force / area : 0.0;  // σ_w of §4.3
    wall.velocity = -servo_outward_velocity(wall.servo, stress, wall.stiffness, area, dt, v_cap);
  }
}

void Simulation::gather_forces() {
  const std::size_t n = particles.size();
  Vec3* f = particles.force.data();
  Vec3* t = particles.torque.data();
  const double* m = particles.mass.data();
  std::size_t total = 0;
  for (const auto& wall : walls) total += wall.contacts.size();
    // One wall at a time (a ball can touch two walls); a ball appears once per wall.
#pragma omp parallel if (total > parallel_min_items)
  for (const auto& wall : walls) {
    const WallContact* cs = wall.contacts.data();
    const std::size_t nc = wall.contacts.size();
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < nc; ++c) {
      f[cs[c].slot] += cs[c].force_on_ball;
      t[cs[c].slot] += cs[c].torque_on_ball;
    }
  }
  const std::uint32_t* off = contacts.incidence_offset.data();
  const Vec3* cf = contacts.cross_force.data();
  const Vec3* ct = contacts.cross_torque.data();
  // Gravity acts on the physical mass, not on the density-scaled inertial mass.
  const Vec3 g = integration.gravity * (1.0 / integration.density_scale);
  // Without gravity a ball with no cross-block contact has nothing to add: skip it rather than
  // re-read and re-write its force and moment.
  const bool no_gravity = g == Vec3{};
#pragma omp parallel for schedule(static) if (n > parallel_min_items)
  for (std::size_t p = 0; p < n; ++p) {
    if (no_gravity && off[p] == off[p + 1]) continue;
    Vec3 fp = f[p] + m[p] * g, tp = t[p];
    for (std::uint32_t e = off[p]; e < off[p + 1]; ++e) {
      fp += cf[e];
      tp += ct[e];
    }
    f[p] = fp;
    t[p] = tp;
  }
}

void Simulation::advance_boundaries() {
  for (auto& wall : walls) wall.advance(dt);
  if (!domain.any_periodic()) return;
  // Affine remap of a strained periodic cell about its centre; velocities stay peculiar.
  Vec3 scale{1, 1, 1}, centre{};
  double max_strain = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!domain.periodic[k] || domain.compression_rate[k] == 0.0) continue;
    const double len = domain.hi[k] - domain.lo[k];
    const double new_len = len - domain.compression_rate[k] * domain.initial_length[k] * dt;
    centre[k] = 0.5 * (domain.lo[k] + domain.hi[k]);
    domain.lo[k] = centre[k] - 0.5 * new_len;
    domain.hi[k] = centre[k] + 0.5 * new_len;
    scale[k] = new_len / len;
    max_strain = std::max(max_strain, std::abs(1.0 - scale[k]));
  }
  if (max_strain == 0.0) return;
  Vec3* x = particles.position.data();
  Vec3* xr = ref_position_.data();
  const std::size_t n = particles.size();
  const bool ref = ref_position_.size() == n;
#pragma omp parallel for schedule(static) if (n > parallel_min_items)
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = centre + hadamard(x[i] - centre, scale);
    if (ref) xr[i] = centre + hadamard(xr[i] - centre, scale);
  }
  affine_strain_since_rebuild_ += max_strain;
}

void Simulation::cycle_once() {
  using clock = std::chrono::steady_clock;
  auto lap = [](clock::time_point& t0, double& acc) {
    const auto t1 = clock::now();
    acc += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  auto t = clock::now();
  if (dt <= 0.0) update_time_step();
  if (needs_rebuild()) {
    const bool resort = neighbor.sort_interval > 0 && step - last_sort_step_ >= neighbor.sort_interval;
    rebuild(resort || counters.rebuilds == 0);
  }
  lap(t, counters.neighbor_s);
  // The radii the contact laws see, once per cycle (crushed_radius_factor).
  const double* contact_radius = contact_radii(contact_radius_);
  compute_ball_forces(contact_radius);
  lap(t, counters.ball_forces_s);
  compute_wall_forces(contact_radius);
  apply_servo();
  lap(t, counters.wall_forces_s);
  if (crushing.settings.enabled) {
    // On this cycle's contact forces (tested in the force loop, and the wall contacts); a crushed
    // grain's softer springs act from the next cycle.
    crushing.check(crushing_target());
    lap(t, counters.crushing_s);
  }
  gather_forces();
  lap(t, counters.gather_s);
  max_move_since_rebuild_ = leapfrog_step(particles, integration, dt, ref_position_, ref_radius_);
  advance_boundaries();
  ++step;
  time += dt;
  lap(t, counters.integrate_s);
  const std::uint64_t every = crushing.settings.check_interval;
  if (crushing.settings.enabled && every > 0 && step % every == 0) {
    // A recovered grain is stiffer: check Δt against it at once, not at the next scheduled estimate.
    if (crushing.update_recovery(crushing_target())) update_time_step();
    lap(t, counters.crushing_s);
  }
  if (integration.timestep_interval > 0 && step % static_cast<std::uint64_t>(integration.timestep_interval) == 0) {
    update_time_step();
    lap(t, counters.timestep_s);
  }
}

std::uint64_t Simulation::cycle(std::uint64_t n, const std::function<bool()>& every, std::uint64_t every_interval) {
  for (std::uint64_t k = 0; k < n; ++k) {
    cycle_once();
    if (every && step % every_interval == 0 && !every()) return k + 1;
  }
  return n;
}

double Simulation::critical_time_step() const {
  return visit_law(contact_law, [&](const auto& law) { return critical_time_step_impl(law); });
}

template <class Law>
double Simulation::critical_time_step_impl(const Law& law) const {
  const std::size_t n = particles.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  std::vector<double> scratch;
  const double* r = contact_radii(scratch);
  const auto& sf = particles.stiffness_factor;
  // The laws' tangent stiffnesses at the current overlaps (a Hertz spring stiffens as it closes).
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    // A linear spring is rated once it touched; a stiffening one at every positive overlap, also
    // one that appeared since the last cycle (a radius increment).
    double overlap = 0.0;
    if constexpr (Law::stiffens_with_overlap) {
      overlap = pair_overlap(c, r);
      if (!(overlap > 0.0)) continue;
    } else if (!(contacts.state[c] & bits(ContactState::touching))) {
      continue;
    }
    const std::uint32_t i = contacts.a[c], j = contacts.b[c];
    const NormalResponse k = law.pair(r[i], r[j], sf[i], sf[j], overlap);
    const double kmax = std::max(k.kn, k.ks);
    kt[i] += kmax;
    kt[j] += kmax;
    kr[i] += k.ks * r[i] * r[i];
    kr[j] += k.ks * r[j] * r[j];
  }
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (contacts.bond[c] < 0) continue;
    // Bond springs (docs/model.md §3.4): translational max(k̄_n, k̄_s) Ā, rotational
    // max(k̄_n Ī, k̄_s J̄) + k̄_s Ā R_p².
    const ParallelBond b = bonds.bond(static_cast<std::size_t>(contacts.bond[c]));
    const double kn = b.kn * b.stiffness_scale, ks = b.ks * b.stiffness_scale;
    const double area = b.area();
    const double rot = std::max(kn * b.inertia(), ks * b.polar_inertia());
    for (const std::uint32_t q : {contacts.a[c], contacts.b[c]}) {
      kt[q] += std::max(kn, ks) * area;
      kr[q] += rot + ks * area * r[q] * r[q];
    }
  }
  for (const auto& wall : walls)
    for (const auto& c : wall.contacts) {
      // As for the pairs: the wall's distance only where the law's stiffness depends on it.
      double overlap = 0.0;
      if constexpr (Law::stiffens_with_overlap) {
        overlap = r[c.slot] - wall.distance(particles.position[c.slot]);
        if (!(overlap > 0.0)) continue;
      } else if (c.kn <= 0.0) {
        continue;
      }
      const NormalResponse k = law.wall(r[c.slot], sf[c.slot], overlap);
      kt[c.slot] += std::max(k.kn, k.ks);
      kr[c.slot] += k.ks * r[c.slot] * r[c.slot];
    }
  double dt_min = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < n; ++p) {
    // A ball without contacts is rated as if it touched one equal ball, so that a loose
    // packing does not start with an unbounded step.
    const ContactStiffness k1 = law.isolated(r[p]);
    const double ktp = std::max(kt[p], std::max(k1.kn, k1.ks));
    const double krp = std::max(kr[p], k1.ks * r[p] * r[p]);
    if (ktp > 0.0) dt_min = std::min(dt_min, std::sqrt(particles.mass[p] / ktp));
    if (krp > 0.0) dt_min = std::min(dt_min, std::sqrt(particles.inertia[p] / krp));
  }
  return dt_min;
}

double Simulation::pair_overlap(std::size_t c, const double* contact_radius) const {
  Vec3 d = particles.position[contacts.b[c]] - particles.position[contacts.a[c]];
  domain.minimum_image(d);
  return contact_radius[contacts.a[c]] + contact_radius[contacts.b[c]] - norm(d);
}

void Simulation::update_time_step() {
  const double limit = integration.safety_factor * critical_time_step();
  if (integration.fixed_timestep > 0.0) {
    if (integration.fixed_timestep > limit)
      throw InputError(
          fmt::format("integration.timestep = {:.4g} s is above the stable limit {:.4g} s (safety factor {} × critical "
                      "time step at step {}); lower it, or omit it for the automatic time step",
                      integration.fixed_timestep, limit, integration.safety_factor, step));
    dt = integration.fixed_timestep;
  } else {
    if (!std::isfinite(limit)) throw SimulationError("no particles: cannot estimate a time step");
    dt = limit;
  }
}

double Simulation::kinetic_energy() const {
  const auto& p = particles;
  return chunked_sum(p.size(), [&](std::size_t i) {
    return 0.5 * (p.mass[i] * norm2(p.velocity[i]) + p.inertia[i] * norm2(p.angular_velocity[i]));
  });
}

double Simulation::strain_energy() const {
  std::vector<double> scratch;
  const double* r = contact_radii(scratch);
  const auto& sf = particles.stiffness_factor;
  // The springs of the contact law: ∫F_n dU_n of each overlap and |F_s|²/2K_s of the stored shear.
  double e = visit_law(contact_law, [&](const auto& law) {
    double sum = chunked_sum(contacts.size(), [&](std::size_t c) {
      const std::uint32_t i = contacts.a[c], j = contacts.b[c];
      const double overlap = pair_overlap(c, r);
      if (overlap <= 0.0 && !(contacts.state[c] & bits(ContactState::touching))) return 0.0;
      const NormalResponse k = law.pair(r[i], r[j], sf[i], sf[j], overlap);
      double s = overlap > 0.0 ? law.normal_energy(k, overlap) : 0.0;
      if (k.ks > 0.0) s += 0.5 * norm2(contacts.shear_force[c]) / k.ks;
      return s;
    });
    for (const auto& wall : walls)
      for (const auto& c : wall.contacts) {
        const double overlap = r[c.slot] - wall.distance(particles.position[c.slot]);
        if (overlap <= 0.0 && c.kn <= 0.0) continue;
        const NormalResponse k = law.wall(r[c.slot], sf[c.slot], overlap);
        if (overlap > 0.0) sum += law.normal_energy(k, overlap);
        if (k.ks > 0.0) sum += 0.5 * norm2(c.history.shear_force) / k.ks;
      }
    return sum;
  });
  e += chunked_sum(contacts.size(), [&](std::size_t c) {
    if (contacts.bond[c] < 0) return 0.0;
    const ParallelBond b = bonds.bond(static_cast<std::size_t>(contacts.bond[c]));
    const double kn = b.kn * b.stiffness_scale, ks = b.ks * b.stiffness_scale;
    if (kn <= 0.0 || ks <= 0.0) return 0.0;
    return 0.5 * (b.fn * b.fn / (kn * b.area()) + norm2(b.fs) / (ks * b.area()) +
                  b.mt * b.mt / (ks * b.polar_inertia()) + norm2(b.mb) / (kn * b.inertia()));
  });
  return e;
}

double Simulation::unbalanced_force_ratio() const {
  const auto& p = particles;
  double free_balls = 0.0;
  const double sum_unb = chunked_sum(p.size(), [&](std::size_t i) {
    return has_flag(p.flags[i], ParticleFlag::fixed_velocity) ? 0.0 : norm(p.force[i]);
  });
  for (std::size_t i = 0; i < p.size(); ++i) free_balls += has_flag(p.flags[i], ParticleFlag::fixed_velocity) ? 0 : 1;
  // Force-carrying contacts: touching or bonded, with nonzero force (docs/model.md §5.5).
  double sum_c = chunked_sum(contacts.size(), [&](std::size_t c) { return norm(contacts.force_on_b[c]); });
  double carrying =
      chunked_sum(contacts.size(), [&](std::size_t c) { return norm2(contacts.force_on_b[c]) > 0.0 ? 1.0 : 0.0; });
  for (const auto& wall : walls)
    for (const auto& c : wall.contacts)
      if (c.kn > 0.0) {
        sum_c += norm(c.force_on_ball);
        carrying += 1.0;
      }
  if (free_balls == 0.0) return 0.0;
  if (carrying == 0.0 || sum_c == 0.0) return sum_unb > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  return (sum_unb / free_balls) / (sum_c / carrying);
}

double Simulation::unbalanced_force_ratio(const std::vector<std::uint8_t>& region) const {
  const auto& p = particles;
  auto counted = [&](std::size_t i) { return region[i] != 0 && !has_flag(p.flags[i], ParticleFlag::fixed_velocity); };
  const double sum_unb = chunked_sum(p.size(), [&](std::size_t i) { return counted(i) ? norm(p.force[i]) : 0.0; });
  const double free_balls = chunked_sum(p.size(), [&](std::size_t i) { return counted(i) ? 1.0 : 0.0; });
  auto near = [&](std::size_t c) { return region[contacts.a[c]] != 0 || region[contacts.b[c]] != 0; };
  double sum_c = chunked_sum(contacts.size(), [&](std::size_t c) { return near(c) ? norm(contacts.force_on_b[c]) : 0.0; });
  double carrying = chunked_sum(contacts.size(), [&](std::size_t c) {
    return near(c) && norm2(contacts.force_on_b[c]) > 0.0 ? 1.0 : 0.0;
  });
  for (const auto& wall : walls)
    for (const auto& c : wall.contacts)
      if (c.kn > 0.0 && region[c.slot] != 0) {
        sum_c += norm(c.force_on_ball);
        carrying += 1.0;
      }
  if (free_balls == 0.0) return 0.0;
  if (carrying == 0.0 || sum_c == 0.0) return sum_unb > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  return (sum_unb / free_balls) / (sum_c / carrying);
}

std::size_t Simulation::touching_contacts() const {
  std::size_t n = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c)
    n += ((contacts.state[c] & bits(ContactState::touching)) || contacts.bond[c] >= 0) ? 1 : 0;
  for (const auto& wall : walls) n += wall.touching;
  return n;
}

std::vector<std::uint32_t> Simulation::slot_of_id() const {
  std::vector<std::uint32_t> slot(particles.next_id(), std::numeric_limits<std::uint32_t>::max());
  for (std::uint32_t i = 0; i < particles.size(); ++i) slot[particles.id[i]] = i;
  return slot;
}

void Simulation::add_box_walls() {
  static const char* names[3][2] = {{"xmin", "xmax"}, {"ymin", "ymax"}, {"zmin", "zmax"}};
  for (int k = 0; k < 3; ++k) {
    if (domain.periodic[k]) continue;
    Vec3 n{};
    n[k] = 1.0;
    walls.emplace_back(names[k][0], domain.lo, n);
    walls.emplace_back(names[k][1], domain.hi, -n);
  }
}

std::size_t Simulation::wall_index(const std::string& name) const {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].name == name) return w;
  std::string known;
  for (const auto& w : walls) known += (known.empty() ? "" : ", ") + w.name;
  throw InputError(fmt::format("unknown wall '{}' (walls: {})", name, known.empty() ? "none" : known));
}

double Simulation::wall_area(std::size_t w) const {
  const auto& wall = walls[w];
  if (wall.area) return *wall.area;
  constexpr double aligned = 1.0 - 1e-12;
  // Separation of the two planes facing each other along unit direction e (the platens of a
  // cylinder, or a box's opposite walls); NaN if there is no such pair.
  auto plane_separation = [&](const Vec3& e) {
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo;
    for (const auto& o : walls) {
      if (!o.is_plane()) continue;
      const double c = dot(o.normal, e);
      if (c > aligned) lo = dot(o.point, e);
      if (c < -aligned) hi = dot(o.point, e);
    }
    return hi - lo;
  };
  if (!wall.is_plane()) {
    // A_w = 2π R_w H with H the current platen separation (docs/model.md §4.3).
    double height = plane_separation(wall.normal);
    if (std::isnan(height) && wall.half_extent) height = 2.0 * (*wall.half_extent)[0];
    if (std::isnan(height)) {
      height = 0.0;
      for (int k = 0; k < 3; ++k) height += std::abs(wall.normal[k]) * (domain.hi[k] - domain.lo[k]);
    }
    return 2.0 * std::numbers::pi * wall.radius * height;
  }
  if (wall.half_extent) return 4.0 * (*wall.half_extent)[0] * (*wall.half_extent)[1];
  // A platen of a cylinder: the cylinder's current cross-section π R_w².
  for (const auto& o : walls)
    if (!o.is_plane() && o.inside && std::abs(dot(o.normal, wall.normal)) > aligned)
      return std::numbers::pi * o.radius * o.radius;
  // Axis-aligned box wall: area from the current separations of the other axes' walls (§4.3).
  int axis = -1;
  for (int k = 0; k < 3; ++k)
    if (std::abs(wall.normal[k]) > aligned) axis = k;
  if (axis < 0) return 0.0;
  auto separation = [&](int k) {
    Vec3 e{};
    e[k] = 1.0;
    const double s = plane_separation(e);
    return std::isnan(s) ? domain.hi[k] - domain.lo[k] : s;
  };
  return separation((axis + 1) % 3) * separation((axis + 2) % 3);
}

double Simulation::wall_stress(std::size_t w) const {
  const double area = wall_area(w);
  return area > 0.0 ? walls[w].normal_force / area : 0.0;
}

}  // namespace dembreak
