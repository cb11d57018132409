#pragma once
// The force loop's chunk scratch and its bond pass (engine/Simulation.cpp): shared with
// engine/BondPass.cpp, which is compiled apart with -fno-trapping-math so that the bond pass
// vectorises (CMakeLists.txt) while the contact law keeps the flags its results were pinned with.
#include <cstdint>

#include "core/Vec3.h"

namespace dembreak::force_loop {

// The ball–ball force loop runs over chunks of consecutive contacts in passes. The first
// evaluates the contact law of every contact of the chunk, independently of the others, with
// straight-line code that the compiler vectorises; in a bonded model the second does the same
// for the chunk's parallel bonds; the last, scalar, sums the results onto the balls in contact
// order, as a scalar loop would.
constexpr std::uint32_t chunk_contacts = 256;

/// Per-contact results of one chunk, structure of arrays (unit-stride vector stores).
struct alignas(64) ChunkScratch {
  double tax[chunk_contacts], tay[chunk_contacts], taz[chunk_contacts];  ///< moment on A
  double tbx[chunk_contacts], tby[chunk_contacts], tbz[chunk_contacts];  ///< moment on B
  // New ContactState bits, 64-bit so that the vector loop has one element size (a byte array
  // there would multiply its vectorisation factor by 8 and spill everything).
  std::int64_t state[chunk_contacts];
  std::int64_t ia[chunk_contacts], ib[chunk_contacts];  ///< the pair's slots, widened likewise
  // Kinematics kept for the bond pass (bonded models only).
  double nx[chunk_contacts], ny[chunk_contacts], nz[chunk_contacts];
  double vsx[chunk_contacts], vsy[chunk_contacts], vsz[chunk_contacts];
  double vn[chunk_contacts], spin[chunk_contacts], arm_a[chunk_contacts], arm_b[chunk_contacts];
  double dwx[chunk_contacts], dwy[chunk_contacts], dwz[chunk_contacts];  ///< ω_B − ω_A
  double fn[chunk_contacts];  ///< normal force F·n (compression positive), for the crushing test
  std::int64_t crushes[chunk_contacts];  ///< F·n reaches σ_crush D² of A or B
};

/// The bonded contacts of one chunk and what their bonds exert, structure of arrays indexed by
/// a bond's place m among them.
struct alignas(64) BondScratch {
  std::int64_t k[chunk_contacts];      ///< the contact's place in the chunk
  std::int64_t index[chunk_contacts];  ///< its bond in BondStore
  double fx[chunk_contacts], fy[chunk_contacts], fz[chunk_contacts];  ///< F̄_n n + F̄_s on B
  double fn[chunk_contacts];                                          ///< F̄_n
  double tax[chunk_contacts], tay[chunk_contacts], taz[chunk_contacts];  ///< moment on A
  double tbx[chunk_contacts], tby[chunk_contacts], tbz[chunk_contacts];  ///< moment on B
  std::int64_t failure[chunk_contacts];  ///< BondState after the update (0: intact)
};

/// The columns of BondStore that the bond pass reads and writes.
struct BondColumns {
  double* fn;
  Vec3* fs;
  double* mt;
  Vec3* mb;
  Vec3* normal;
  const double *radius, *kn, *ks, *stiffness_scale, *tensile_strength, *cohesion, *tan_friction;
};

/// The parallel bonds of a chunk's bonded contacts (docs/model.md §2.3–2.4) from the kinematics of
/// the contact pass: updates their columns and writes what each exerts, and its failure code, to
/// `t`. Returns nonzero if a bond reached its strength. Straight-line code over the bonds, with
/// unit-stride access to the columns when the chunk's bonds are consecutive in the store (as
/// the rebuild leaves them until one breaks), so that the compiler vectorises it.
template <bool Consecutive>
std::int64_t bond_pass(const BondColumns& bc, const ChunkScratch& s, BondScratch& t, std::int64_t nb,
                       std::int64_t first, double h, double moment_factor);

}  // namespace dembreak::force_loop
