// libFuzzer target: any bytes as a checkpoint's payload, wrapped in a valid header and checksum so
// that the fuzzer reaches the payload's reader and its consistency checks instead of stopping at
// the checksum, under every format version the reader reads (the seeds are of several). The
// reader must load the model or refuse it with an InputError, and so must each stage's decoding of
// the loaded stage progress; any other exception, a crash or a sanitizer report is a finding. Seed
// corpus: corpus/checkpoint (the payloads of small real checkpoints in formats 5 and 6, one of the
// latter given a drill stage's progress).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "engine/Simulation.h"
#include "stage/StageProgress.h"

namespace {

template <class Progress>
void decode(const dembreak::StageState& state) {
  try {
    (void)state.load<Progress>();
  } catch (const dembreak::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("dembreak-fuzz-" + std::to_string(getpid()) + ".ckpt");
  const char magic[16] = {'D', 'E', 'M', 'B', 'R', 'E', 'A', 'K', '-', 'C', 'K', 'P', 'T', '\n', 0, 0};
  const std::uint32_t bom = 0x01020304u;
  const std::uint64_t length = size, sum = dembreak::checkpoint_checksum({reinterpret_cast<const char*>(data), size});
  for (std::uint32_t version = dembreak::oldest_readable_checkpoint_version;
       version <= dembreak::checkpoint_format_version; ++version) {
    std::string bytes(magic, sizeof magic);
    bytes.append(reinterpret_cast<const char*>(&version), 4);
    bytes.append(reinterpret_cast<const char*>(&bom), 4);
    bytes.append(reinterpret_cast<const char*>(&length), 8);
    bytes.append(reinterpret_cast<const char*>(data), size);
    bytes.append(reinterpret_cast<const char*>(&sum), 8);
    std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    dembreak::Simulation sim;
    dembreak::RunPosition pos;
    try {
      dembreak::read_checkpoint(file, sim, pos);
    } catch (const dembreak::InputError&) {
      continue;
    }
    decode<dembreak::PackProgress>(pos.stage_state);
    decode<dembreak::DrillProgress>(pos.stage_state);
    decode<dembreak::FloaterProgress>(pos.stage_state);
    decode<dembreak::TriaxialProgress>(pos.stage_state);
  }
  return 0;
}
