#pragma once
// The contact-law evaluator (docs/model.md §1): the one place where a law's stiffness, normal
// force, shear-history update, stored energy and time-step stiffness are written. A law is a small
// value type with `pair` and `wall` (the normal response of a ball–ball and a ball–wall geometry);
// the force loops, the time-step estimate, the strain energy and the drilling softening are
// templates over it and meet the scenario's choice only through visit_law. Adding a law: a
// parameter struct, an evaluator type below, a case in visit_law (ARCHITECTURE.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "contact/LinearContact.h"
#include "contact/ShearRotation.h"
#include "core/Vec3.h"

namespace dembreak {

enum class ContactModel : std::uint8_t {
  linear,         ///< docs/model.md §1.1–1.3
  hertz_mindlin,  ///< docs/model.md §1.4
};

/// Parameters of the Hertz–Mindlin law (docs/model.md §1.4; PFC's `hertz` model without its
/// damping and slip-memory options).
struct HertzMindlinContact {
  double shear_modulus = 0.0;      ///< G of the grains [Pa]
  double poisson_ratio = 0.0;      ///< ν of the grains, in [0, 0.5)
  double timestep_overlap = 0.05;  ///< U_ref / R rating a ball without contacts in Δt_crit
};

/// The scenario's contact law: which model, with the parameters of each (only the selected one is
/// used; the other keeps its defaults so that a checkpoint stores one fixed layout).
struct ContactLaw {
  ContactModel model = ContactModel::linear;
  LinearContact linear;
  HertzMindlinContact hertz;
};

/// Normal response of one contact at overlap U_n: force (compression positive) and the tangent
/// stiffnesses that the shear increment, the servo and the time-step estimate use.
struct NormalResponse {
  double fn = 0.0;
  double kn = 0.0;
  double ks = 0.0;
};

/// The linear law (docs/model.md §1.1–1.2), one type per stiffness convention so that the force
/// loop is straight-line code.
template <StiffnessConvention C>
struct LinearLaw {
  static constexpr bool stiffens_with_overlap = false;
  LinearContact p;

  NormalResponse pair(double ra, double rb, double sa, double sb, double overlap) const {
    const ContactStiffness k = p.pair_as<C>(ra, rb, sa, sb);
    return {k.kn * overlap, k.kn, k.ks};  // F_n = K_n U_n
  }
  NormalResponse wall(double r, double s, double overlap) const {
    const ContactStiffness k = p.wall(r, s);
    return {k.kn * overlap, k.kn, k.ks};
  }
  /// ½ K_n U_n² (docs/model.md §1.1).
  static double normal_energy(const NormalResponse& nr, double overlap) { return 0.5 * nr.kn * overlap * overlap; }
  /// Stiffness a ball without contacts is rated with in the time-step estimate: one equal ball.
  ContactStiffness isolated(double r) const {
    const NormalResponse nr = pair(r, r, 1.0, 1.0, 0.0);
    return {nr.kn, nr.ks};
  }
};

/// The Hertz–Mindlin law (docs/model.md §1.4).
struct HertzMindlinLaw {
  /// K_n ∝ √U_n: the time-step estimate rates every overlapping pair at its overlap, and a jump in
  /// the overlaps (radius expansion) needs a new estimate at once.
  static constexpr bool stiffens_with_overlap = true;
  HertzMindlinContact p;

  /// Response at overlap U of a contact with R̄ (docs/model.md §1.4), its springs scaled by s:
  /// F_n = h_n U^{3/2} with h_n = 2G√(2R̄) / (3(1−ν)); K_n = dF_n/dU = G√(2R̄U) / (1−ν);
  /// K_s = 2√2 G√(R̄U) / (2−ν) = 2 (3G²(1−ν)R̄ F_n)^{1/3} / (2−ν) (Mindlin–Deresiewicz, no slip).
  NormalResponse response(double rbar, double overlap, double s) const {
    const double u = overlap > 0.0 ? overlap : 0.0;
    const double root = std::sqrt(2.0 * rbar * u);  // √(2R̄U)
    const double kn = s * p.shear_modulus * root / (1.0 - p.poisson_ratio);
    const double ks = s * (2.0 * p.shear_modulus * root / (2.0 - p.poisson_ratio));
    return {(2.0 / 3.0) * kn * u, kn, ks};  // F_n = (2/3) K_n U
  }

  NormalResponse pair(double ra, double rb, double sa, double sb, double overlap) const {
    // R̄ = 2 R_A R_B / (R_A + R_B) (PFC's hertz model; R̄ = 2R* of Hertz's theory).
    return response(2.0 * ra * rb / (ra + rb), overlap, LinearContact::series_factor(sa, sb));
  }
  /// R̄ = R for a ball on a wall: the ball meets its mirror image, as on a pfc4 wall (§1.2).
  NormalResponse wall(double r, double s, double overlap) const { return response(r, overlap, s); }
  /// ∫F_n dU_n = (2/5) F_n U_n.
  static double normal_energy(const NormalResponse& nr, double overlap) {
    return overlap > 0.0 ? 0.4 * nr.fn * overlap : 0.0;
  }
  /// A Hertz spring has no stiffness before it touches; a ball without contacts is rated with one
  /// equal ball at the reference overlap U_ref = timestep_overlap R.
  ContactStiffness isolated(double r) const {
    const NormalResponse nr = pair(r, r, 1.0, 1.0, p.timestep_overlap * r);
    return {nr.kn, nr.ks};
  }
};

/// Calls f with the evaluator of the scenario's law (a different type, hence a different
/// instantiation, per law and stiffness convention).
template <class F>
decltype(auto) visit_law(const ContactLaw& law, F&& f) {
  if (law.model == ContactModel::hertz_mindlin) return std::forward<F>(f)(HertzMindlinLaw{law.hertz});
  switch (law.linear.convention) {
    case StiffnessConvention::pfc4:
      return std::forward<F>(f)(LinearLaw<StiffnessConvention::pfc4>{law.linear});
    case StiffnessConvention::pfc5:
      return std::forward<F>(f)(LinearLaw<StiffnessConvention::pfc5>{law.linear});
    case StiffnessConvention::constant:
      break;
  }
  return std::forward<F>(f)(LinearLaw<StiffnessConvention::constant>{law.linear});
}

/// Whether the scenario's law stiffens as a contact closes (see HertzMindlinLaw).
inline bool stiffens_with_overlap(const ContactLaw& law) {
  return visit_law(law, [](const auto& l) { return std::decay_t<decltype(l)>::stiffens_with_overlap; });
}

/// The normal response of a ball–ball contact under the scenario's law, for code outside the force
/// loops (the drilling softening, diagnostics).
inline NormalResponse pair_response(const ContactLaw& law, double ra, double rb, double sa, double sb, double overlap) {
  return visit_law(law, [&](const auto& l) { return l.pair(ra, rb, sa, sb, overlap); });
}

/// Kinematics of one ball–ball contact (docs/model.md §0.3; A, B by id, n from A to B).
struct BallBallKinematics {
  double ra, rb;     ///< contact radii
  double sa, sb;     ///< stiffness factors (crushing, drilling)
  double overlap;    ///< U_n = R_A + R_B − d (negative: open)
  Vec3 n;            ///< unit normal from A to B
  Vec3 vs;           ///< shear part of the relative velocity at the contact point
  double spin_n_dt;  ///< ½ (ω_A + ω_B)·n Δt
  double friction;   ///< μ = min(μ_A, μ_B)
};

/// What a contact evaluation returns: F_n, the updated F_s (the new history), whether it slides.
struct ContactForce {
  double fn = 0.0;
  Vec3 fs;
  bool touching = false;
  bool slides = false;
  double kn = 0.0;  ///< tangent normal stiffness (0 when open)
};

/// One ball–ball contact (docs/model.md §1.1): F_n from the law; F_s rotated into the new plane,
/// incremented by −K_s ΔU_s with the law's tangent K_s, capped at μF_n; an open contact exerts
/// nothing and forgets its shear force. Straight-line code: the force loop vectorises over it.
template <class Law>
inline ContactForce ball_ball_contact(const Law& law, const BallBallKinematics& k, const Vec3& stored_shear, double h) {
  const NormalResponse nr = law.pair(k.ra, k.rb, k.sa, k.sb, k.overlap);
  const bool touching = k.overlap > 0.0;
  // A contact that was open has F_s = 0 (kept so below), so the stored F_s needs no state test.
  Vec3 fs = rotate_shear_into_plane(stored_shear, k.n, k.spin_n_dt) - (nr.ks * h) * k.vs;
  const double fs2 = norm2(fs), limit = k.friction * nr.fn;
  fs *= coulomb_scale(fs2, limit);
  const bool slides = fs2 > limit * limit;
  return {touching ? nr.fn : 0.0, select(touching, fs, Vec3{}), touching, slides, touching ? nr.kn : 0.0};
}

/// Shear update of a ball–wall contact (docs/model.md §1.1 steps 1–3, with the wall's previous
/// normal): `shear` is the stored F_s (force on the ball), updated in place; returns true if the
/// contact slides.
inline bool update_shear_force(Vec3& shear, const Vec3& n_old, const Vec3& n, bool was_touching, const Vec3& spin_dt,
                               const Vec3& shear_displacement, double ks, double friction_limit) {
  if (was_touching) {
    shear = rotate_into_plane(shear, n_old, n, spin_dt);
  } else {
    shear = Vec3{};
  }
  shear -= ks * shear_displacement;
  const double fs2 = norm2(shear);
  if (fs2 > friction_limit * friction_limit) {
    shear *= (friction_limit > 0.0 ? friction_limit / std::sqrt(fs2) : 0.0);
    return true;
  }
  return false;
}

/// One ball–wall contact that touches (docs/model.md §1.1, §4.1–4.2; the wall is A, n points into
/// the ball): F_n from the law, the shear history by update_shear_force with the law's tangent K_s.
template <class Law>
inline ContactForce ball_wall_contact(const Law& law, double r, double s, double overlap, const Vec3& n_old,
                                      const Vec3& n, bool was_touching, const Vec3& spin_dt,
                                      const Vec3& shear_displacement, double friction, Vec3& shear) {
  const NormalResponse nr = law.wall(r, s, overlap);
  const bool slides =
      update_shear_force(shear, n_old, n, was_touching, spin_dt, shear_displacement, nr.ks, friction * nr.fn);
  return {nr.fn, shear, true, slides, nr.kn};
}

}  // namespace dembreak
