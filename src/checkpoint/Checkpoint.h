#pragma once
// Checkpoint files: a versioned binary image of a Simulation plus the scenario runner's
// position, with a checksum. Layout:
//   magic "DEMBREAK-CKPT\n\0\0" (16 B) | format version u32 | byte-order mark u32 |
//   payload size u64 | payload | FNV-1a-64 of the payload u64
// A truncated, corrupted or foreign file, or one of an unknown version, is refused with InputError.
// A folder of its own above the engine, since it holds a whole Simulation; the byte format it is
// made of (io/BinaryStream.h, io/CheckpointFormat.h) lies below the engine, which serialises itself.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/Simulation.h"
#include "io/CheckpointFormat.h"
#include "io/StageState.h"

namespace dembreak {


/// Where the scenario runner stands when the checkpoint is written.
struct RunPosition {
  /// The format the file was written in (set by read_checkpoint; not stored in the payload).
  std::uint32_t format_version = checkpoint_format_version;
  std::uint64_t next_stage = 0;    ///< index of the stage to run or to continue
  std::uint64_t stage_cycles = 0;  ///< cycles that stage has already run
  /// The stage's progress record (format 6; converted from the counters of older files), which
  /// only that stage decodes; empty when the stage has not begun.
  StageState stage_state;
  std::string stage_signature;     ///< "type:name;…" of the writing scenario's stages
  std::string rng_state;           ///< the seeded generator's state
  std::string reports_json;        ///< summary reports of the finished stages
  std::string history_csv;         ///< history rows written so far
  /// The running stage's largest inertial number so far (format 5; 0 from older files), so that a
  /// resumed stage reports the maximum over all its cycles, not only those after the resume.
  double max_inertial_number = 0.0;
  /// The writing run's resolved scenario without its [output] table (format 5; empty from older
  /// files): a resume under other settings is refused instead of mixing two scenarios.
  std::string resolved_scenario;
};

/// FNV-1a over a checkpoint's payload: the checksum stored after it.
std::uint64_t checkpoint_checksum(std::string_view payload);

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim, const RunPosition& run);
/// Replaces sim's state and run with the file's. Throws InputError naming the file and fault.
void read_checkpoint(const std::filesystem::path& path, Simulation& sim, RunPosition& run);

}  // namespace dembreak
