#include "checkpoint/Checkpoint.h"

#include <fmt/format.h>

#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/BinaryStream.h"

namespace dembreak {

namespace {

constexpr std::array<char, 16> magic{'D', 'E', 'M', 'B', 'R', 'E', 'A', 'K', '-', 'C', 'K', 'P', 'T', '\n', 0, 0};
constexpr std::uint32_t byte_order_mark = 0x01020304u;
constexpr std::size_t header_size = magic.size() + 4 + 4 + 8;

}  // namespace

std::uint64_t checkpoint_checksum(std::string_view payload) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : payload) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

void write_checkpoint(const std::filesystem::path& path, const Simulation& sim, const RunPosition& run) {
  BinaryWriter payload;
  payload.put(run.next_stage);
  payload.put(run.stage_cycles);
  payload.put_string(run.stage_state.bytes());
  payload.put_string(run.stage_signature);
  payload.put_string(run.rng_state);
  payload.put_string(run.reports_json);
  payload.put_string(run.history_csv);
  payload.put(run.max_inertial_number);
  payload.put_string(run.resolved_scenario);
  sim.save_state(payload);

  BinaryWriter file;
  file.buffer.append(magic.data(), magic.size());
  file.put(checkpoint_format_version);
  file.put(byte_order_mark);
  file.put<std::uint64_t>(payload.buffer.size());
  file.buffer += payload.buffer;
  file.put(checkpoint_checksum(payload.buffer));
  write_file_atomically(path, file.buffer);
}

void read_checkpoint(const std::filesystem::path& path, Simulation& sim, RunPosition& run) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("checkpoint '{}': is a folder, not a checkpoint file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("checkpoint '{}': cannot open it", path.string()));
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto refuse = [&](const std::string& why) {
    return InputError(fmt::format("checkpoint '{}': {}", path.string(), why));
  };
  if (data.size() < magic.size() || data.compare(0, magic.size(), magic.data(), magic.size()) != 0)
    throw refuse("not a dembreak checkpoint (wrong magic bytes)");
  if (data.size() < header_size + 8) throw refuse("truncated (shorter than its header)");
  BinaryReader header(std::string_view(data).substr(magic.size()));
  const auto version = header.get<std::uint32_t>();
  const auto bom = header.get<std::uint32_t>();
  const auto size = header.get<std::uint64_t>();
  if (bom != byte_order_mark) throw refuse("written on a machine of another byte order");
  if (version < oldest_readable_checkpoint_version || version > checkpoint_format_version)
    throw refuse(fmt::format("format version {}, but this dembreak reads versions {} to {}; regenerate it with "
                             "this dembreak (or run the dembreak that wrote it)",
                             version, oldest_readable_checkpoint_version, checkpoint_format_version));
  if (data.size() != header_size + size + 8)
    throw refuse(fmt::format("truncated or padded: {} bytes, the header announces {}", data.size(),
                             header_size + size + 8));
  const std::string_view payload = std::string_view(data).substr(header_size, size);
  std::uint64_t stored = 0;
  std::memcpy(&stored, data.data() + header_size + size, sizeof stored);
  if (checkpoint_checksum(payload) != stored) throw refuse("checksum mismatch: the file is corrupted");
  try {
    BinaryReader r(payload);
    RunPosition pos;
    pos.format_version = version;
    r.get(pos.next_stage);
    r.get(pos.stage_cycles);
    std::array<std::uint64_t, 3> stage_aux{};
    std::vector<double> stage_values;
    if (version >= 6)
      pos.stage_state = StageState(r.get_string(), path.string());
    else
      r.get(stage_aux);
    pos.stage_signature = r.get_string();
    pos.rng_state = r.get_string();
    pos.reports_json = r.get_string();
    pos.history_csv = r.get_string();
    if (version >= 5) {
      r.get(pos.max_inertial_number);
      pos.resolved_scenario = r.get_string();
      if (version == 5) r.get_vector(stage_values);
    }
    // The runner of formats 2–5 continued a stage that had cycled or whose first counter was set,
    // and began the others afresh, dropping what they had kept.
    if (version < 6 && (pos.stage_cycles > 0 || stage_aux[0] > 0))
      pos.stage_state = StageState::from_legacy(stage_aux, stage_values, path.string());
    Simulation restored;
    restored.load_state(r, version);
    if (r.remaining() != 0) throw BinaryFormatError(fmt::format("{} unread bytes at the end", r.remaining()));
    sim = std::move(restored);
    run = std::move(pos);
  } catch (const BinaryFormatError& e) {
    throw refuse(fmt::format("inconsistent content ({})", e.what()));
  }
}

}  // namespace dembreak
