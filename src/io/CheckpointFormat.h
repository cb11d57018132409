#pragma once
// The checkpoint format's version (checkpoint/Checkpoint.h), here in the byte-format layer so that
// the model's serialisation (engine/SimulationState.cpp) can name it without the checkpoint reader and writer.
#include <cstdint>

namespace dembreak {

// 2: contact history as arrays; 3: grain crushing state, bond failure switch; 4: the crushed grains'
// contact radius; 5: the running stage's largest inertial number, the writer's resolved scenario
// and real-valued stage state; 6: the running stage's progress as that stage's own record
// (StageState) instead of three counters and a list of reals, which older files convert; 7: the
// contact law's model and Hertz–Mindlin parameters (older files: linear).
inline constexpr std::uint32_t checkpoint_format_version = 7;
/// Oldest version read_checkpoint still reads (its missing fields take their defaults).
inline constexpr std::uint32_t oldest_readable_checkpoint_version = 2;

}  // namespace dembreak
