// The stages' progress records in a checkpoint's stage state (io/StageState.h): each record comes
// back field for field, the counters of checkpoint formats 2–5 convert as each record's
// from_legacy documents, and bytes that are not the stage's record are refused naming the
// checkpoint.
//
// Suite names start with "unit" so that `ctest -R unit` selects them.
#include <gtest/gtest.h>

#include <string>

#include "input_error.h"
#include "io/StageState.h"
#include "stage/StageProgress.h"

namespace dembreak {
namespace {

using testing::error_of;

TEST(unitStageProgress, AStateNotBegunIsEveryRecordsDefault) {
  const StageState none;
  EXPECT_TRUE(none.empty());
  const DrillProgress drill = none.load<DrillProgress>();
  EXPECT_EQ(drill.reductions_applied, 0u);
  EXPECT_FALSE(drill.axis_fixed);
  EXPECT_EQ(none.load<FloaterProgress>().passes_begun, 0u);
  EXPECT_FALSE(none.load<PackProgress>().insertion_begun);
  EXPECT_FALSE(none.load<TriaxialProgress>().begun);
  EXPECT_FALSE(none.load<MoveWallProgress>().begun);
}

TEST(unitStageProgress, RecordsComeBackFieldForField) {
  StageState state;
  state.store(DrillProgress{.reductions_applied = 7,
                            .cycling_began_at = 123'456'789'012ull,
                            .balls_deleted = 42,
                            .axis_x = 0.0925,
                            .axis_y = -1.5e-3,
                            .axis_fixed = true});
  EXPECT_FALSE(state.empty());
  const StageState read(state.bytes(), "mid.ckpt");
  const DrillProgress drill = read.load<DrillProgress>();
  EXPECT_EQ(drill.reductions_applied, 7u);
  EXPECT_EQ(drill.cycling_began_at, 123'456'789'012ull);
  EXPECT_EQ(drill.balls_deleted, 42u);
  EXPECT_EQ(drill.axis_x, 0.0925);
  EXPECT_EQ(drill.axis_y, -1.5e-3);
  EXPECT_TRUE(drill.axis_fixed);

  state.store(FloaterProgress{.passes_begun = 2, .balls_removed = 31, .pass_began_at = 4400});
  const FloaterProgress floaters = state.load<FloaterProgress>();
  EXPECT_EQ(floaters.passes_begun, 2u);
  EXPECT_EQ(floaters.balls_removed, 31u);
  EXPECT_EQ(floaters.pass_began_at, 4400u);

  state.store(PackProgress{.insertion_begun = true});
  EXPECT_TRUE(state.load<PackProgress>().insertion_begun);
  state.store(TriaxialProgress{.begun = true});
  EXPECT_TRUE(state.load<TriaxialProgress>().begun);
  state.store(MoveWallProgress{.begun = true, .start_x = 0.25, .start_y = -1e-3, .start_z = 3.0});
  const MoveWallProgress wall = state.load<MoveWallProgress>();
  EXPECT_TRUE(wall.begun);
  EXPECT_EQ(wall.start_x, 0.25);
  EXPECT_EQ(wall.start_y, -1e-3);
  EXPECT_EQ(wall.start_z, 3.0);
}

TEST(unitStageProgress, FormatFiveCountersConvertAsDocumented) {
  // Drill: {reductions applied, cycling began at, balls deleted} and the axis {x, y}.
  const StageState drilled = StageState::from_legacy({10, 6100, 57}, {0.03, 0.031}, "v5.ckpt");
  const DrillProgress drill = drilled.load<DrillProgress>();
  EXPECT_EQ(drill.reductions_applied, 10u);
  EXPECT_EQ(drill.cycling_began_at, 6100u);
  EXPECT_EQ(drill.balls_deleted, 57u);
  EXPECT_TRUE(drill.axis_fixed);
  EXPECT_EQ(drill.axis_x, 0.03);
  EXPECT_EQ(drill.axis_y, 0.031);
  // Before format 5 no axis was kept: the stage finds it again.
  EXPECT_FALSE(StageState::from_legacy({3, 900, 0}, {}, "v4.ckpt").load<DrillProgress>().axis_fixed);
  // Floaters: {passes begun, balls removed, pass began at}.
  const FloaterProgress floaters = StageState::from_legacy({2, 19, 3300}, {}, "v5.ckpt").load<FloaterProgress>();
  EXPECT_EQ(floaters.passes_begun, 2u);
  EXPECT_EQ(floaters.balls_removed, 19u);
  EXPECT_EQ(floaters.pass_began_at, 3300u);
  // Pack and triaxial: a first counter of 1 marked the stage begun.
  EXPECT_TRUE(StageState::from_legacy({1, 0, 0}, {}, "v5.ckpt").load<PackProgress>().insertion_begun);
  EXPECT_TRUE(StageState::from_legacy({1, 0, 0}, {}, "v5.ckpt").load<TriaxialProgress>().begun);
  // All zero: a stage that kept nothing, as one not begun.
  EXPECT_TRUE(StageState::from_legacy({0, 0, 0}, {}, "v5.ckpt").empty());
}

TEST(unitStageProgress, BytesThatAreNotTheRecordAreRefusedNamingTheCheckpoint) {
  StageState drilled;
  drilled.store(DrillProgress{.reductions_applied = 4, .axis_fixed = true});
  const std::string bytes = drilled.bytes();
  const auto refusal = [](const std::string& state) {
    return error_of([&] { (void)StageState(state, "runs/mid.ckpt").load<DrillProgress>(); });
  };
  const std::string truncated = refusal(bytes.substr(0, bytes.size() - 1));
  EXPECT_CONTAINS(truncated, "checkpoint 'runs/mid.ckpt'");
  EXPECT_CONTAINS(truncated, "not a drill progress record");
  EXPECT_CONTAINS(refusal(bytes + '\0'), "longer than the record");
  EXPECT_CONTAINS(refusal(bytes.substr(0, 1)), "not a drill progress record");
  // Another stage's record, a boolean neither 0 nor 1, an unknown layout, cut legacy counters.
  StageState floaters;
  floaters.store(FloaterProgress{.passes_begun = 1});
  EXPECT_CONTAINS(refusal(floaters.bytes()), "runs/mid.ckpt");
  std::string not_bool = bytes;
  not_bool.back() = 2;
  EXPECT_CONTAINS(refusal(not_bool), "boolean");
  std::string other_layout = bytes;
  other_layout[0] = 9;
  EXPECT_CONTAINS(refusal(other_layout), "unknown layout");
  const std::string legacy = StageState::from_legacy({1, 2, 3}, {0.5, 0.5}, "").bytes();
  EXPECT_CONTAINS(refusal(legacy.substr(0, legacy.size() - 4)), "runs/mid.ckpt");
  EXPECT_CONTAINS(refusal(legacy + "junk"), "longer than the record");
}

}  // namespace
}  // namespace dembreak
