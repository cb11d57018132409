#pragma once
// The progress records of the stages that resume mid-way, which each stage keeps in
// StageContext::stage_state (io/StageState.h) so that a checkpoint carries it. `members` lists the
// fields in the order the checkpoint holds them, so a changed record needs a new checkpoint format;
// `from_legacy` reads the counters and reals that checkpoint formats 2–5 kept instead.
#include <array>
#include <cstdint>
#include <vector>

namespace dembreak {

/// The pack stage; begun only when a signal stopped the insertion, which a resume repeats.
struct PackProgress {
  static constexpr const char* label = "pack progress";
  bool insertion_begun = false;

  template <class V>
  void members(V& v) {
    v(insertion_begun);
  }
  static PackProgress from_legacy(const std::array<std::uint64_t, 3>& stage_aux, const std::vector<double>&) {
    return {.insertion_begun = stage_aux[0] > 0};
  }
};

/// The drill stage (docs/model.md §5.4): the reductions so far and the axis fixed when drilling
/// began (the servo walls move on while it is drilled).
struct DrillProgress {
  static constexpr const char* label = "drill progress";
  std::uint64_t reductions_applied = 0;
  std::uint64_t cycling_began_at = 0;  ///< stage cycle at which the cycling after the last reduction began
  std::uint64_t balls_deleted = 0;     ///< by the last reduction, the one that deletes
  double axis_x = 0.0, axis_y = 0.0;
  bool axis_fixed = false;

  template <class V>
  void members(V& v) {
    v(reductions_applied), v(cycling_began_at), v(balls_deleted), v(axis_x), v(axis_y), v(axis_fixed);
  }
  /// Formats 2–5: stage_aux = {reductions applied, cycling began at, balls deleted}; stage_values
  /// = {axis x, axis y} from format 5 on (older files drilled about the axis found on resuming).
  static DrillProgress from_legacy(const std::array<std::uint64_t, 3>& stage_aux,
                                   const std::vector<double>& stage_values) {
    const bool fixed = stage_values.size() == 2;
    return {.reductions_applied = stage_aux[0],
            .cycling_began_at = stage_aux[1],
            .balls_deleted = stage_aux[2],
            .axis_x = fixed ? stage_values[0] : 0.0,
            .axis_y = fixed ? stage_values[1] : 0.0,
            .axis_fixed = fixed};
  }
};

/// The remove_floaters stage.
struct FloaterProgress {
  static constexpr const char* label = "remove_floaters progress";
  std::uint64_t passes_begun = 0;
  std::uint64_t balls_removed = 0;
  std::uint64_t pass_began_at = 0;  ///< stage cycle at which the current pass's re-equilibration began

  template <class V>
  void members(V& v) {
    v(passes_begun), v(balls_removed), v(pass_began_at);
  }
  /// Formats 2–5: stage_aux = {passes begun, balls removed, pass began at}.
  static FloaterProgress from_legacy(const std::array<std::uint64_t, 3>& stage_aux, const std::vector<double>&) {
    return {.passes_begun = stage_aux[0], .balls_removed = stage_aux[1], .pass_began_at = stage_aux[2]};
  }
};

/// The move_wall stage: where the wall stood when the stage began, so that a resumed stage reports
/// the whole stage's displacement.
struct MoveWallProgress {
  static constexpr const char* label = "move_wall progress";
  bool begun = false;
  double start_x = 0.0, start_y = 0.0, start_z = 0.0;

  template <class V>
  void members(V& v) {
    v(begun), v(start_x), v(start_y), v(start_z);
  }
  /// Formats 2–5 kept nothing for this stage.
  static MoveWallProgress from_legacy(const std::array<std::uint64_t, 3>&, const std::vector<double>&) { return {}; }
};

/// The triaxial stage; begun when an interrupt saved the model of the stage's start, from which a
/// resume reruns every confinement.
struct TriaxialProgress {
  static constexpr const char* label = "triaxial progress";
  bool begun = false;

  template <class V>
  void members(V& v) {
    v(begun);
  }
  static TriaxialProgress from_legacy(const std::array<std::uint64_t, 3>& stage_aux, const std::vector<double>&) {
    return {.begun = stage_aux[0] > 0};
  }
};

}  // namespace dembreak
