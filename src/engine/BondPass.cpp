#include "bond/ParallelBond.h"
#include "engine/ForceLoop.h"

namespace dembreak::force_loop {

template <bool Consecutive>
std::int64_t bond_pass(const BondColumns& bc, const ChunkScratch& s, BondScratch& t, std::int64_t nb,
                       std::int64_t first, double h, double moment_factor) {
  std::int64_t failures = 0;
#pragma GCC ivdep
  for (std::int64_t m = 0; m < nb; ++m) {
    const std::int64_t k = t.k[m];
    const std::int64_t b = Consecutive ? first + m : t.index[m];
    const Vec3 n{s.nx[k], s.ny[k], s.nz[k]};
    const Vec3 vs{s.vsx[k], s.vsy[k], s.vsz[k]};
    const Vec3 dw{s.dwx[k], s.dwy[k], s.dwz[k]};
    const double scale = bc.stiffness_scale[b], radius = bc.radius[b];
    BondUpdateState st{bc.fn[b], bc.fs[b], bc.mt[b], bc.mb[b], bc.normal[b]};
    update_bond_state(st, radius, bc.kn[b] * scale, bc.ks[b] * scale, n, s.spin[k] * n, s.vn[k] * h, vs * h, dw * h);
    // Component stores: an aggregate store goes through memory and stops vectorisation.
    bc.fn[b] = st.fn;
    bc.mt[b] = st.mt;
    bc.fs[b].x = st.fs.x;
    bc.fs[b].y = st.fs.y;
    bc.fs[b].z = st.fs.z;
    bc.mb[b].x = st.mb.x;
    bc.mb[b].y = st.mb.y;
    bc.mb[b].z = st.mb.z;
    bc.normal[b].x = n.x;
    bc.normal[b].y = n.y;
    bc.normal[b].z = n.z;
    const std::int64_t failure = bond_failure_code(st.fn, st.fs, st.mt, st.mb, radius, bc.tensile_strength[b],
                                                   bc.cohesion[b], bc.tan_friction[b], moment_factor);
    t.failure[m] = failure;
    failures |= failure;
    const Vec3 f = st.fn * n + st.fs;
    t.fx[m] = f.x;
    t.fy[m] = f.y;
    t.fz[m] = f.z;
    t.fn[m] = st.fn;
    // M̄ on B, −M̄ on A, plus the moments of the bond's shear force at the contact.
    const Vec3 moment_b = st.mt * n + st.mb;
    const Vec3 nxfs = cross(n, st.fs);
    const Vec3 ta = -moment_b - s.arm_a[k] * nxfs, tb = moment_b - s.arm_b[k] * nxfs;
    t.tax[m] = ta.x;
    t.tay[m] = ta.y;
    t.taz[m] = ta.z;
    t.tbx[m] = tb.x;
    t.tby[m] = tb.y;
    t.tbz[m] = tb.z;
  }
  return failures;
}


template std::int64_t bond_pass<true>(const BondColumns&, const ChunkScratch&, BondScratch&, std::int64_t,
                                      std::int64_t, double, double);
template std::int64_t bond_pass<false>(const BondColumns&, const ChunkScratch&, BondScratch&, std::int64_t,
                                       std::int64_t, double, double);

}  // namespace dembreak::force_loop
