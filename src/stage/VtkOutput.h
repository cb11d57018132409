#pragma once
// VTK output of a run (stage/VtkOutput.cpp): the pieces of one model state (particles, bonds, walls,
// contacts) written by `vtk` stages and, every `[output] vtk_interval` steps, as frames while the
// model cycles; the .pvd collections that list them as time series; and the contact and bond
// force tables of the `forces` stage.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/Simulation.h"
#include "vtk/VtkWriter.h"

namespace dembreak {

class Config;

/// Where and how the pieces of a state are written.
struct VtkOutput {
  std::string directory = "vtk";          ///< relative to --out
  std::string collection = "series.pvd";  ///< relative to --out
  vtk::Encoding encoding;
  bool contacts = true;  ///< also the contacts piece (force chains)
  int cylinder_segments = 64;
};

/// `format` ("binary" | "ascii") and `compress` (binary only, default true) of a table; the keys
/// are named by the caller (a vtk stage's `format`, [output]'s `vtk_format`).
vtk::Encoding read_vtk_encoding(Config& cfg, std::string_view format_key, std::string_view compress_key);

/// The .pvd collections of one run, shared by the vtk stages and the frames. A run lists what it
/// writes; a resumed run begins each collection with the entries of its file up to the time of
/// its checkpoint whose files exist (what the run it continues had written by then), so that it
/// ends with the collection an uninterrupted run writes. A new run into an older run's folder
/// lists none of the older pieces.
class VtkCollections {
 public:
  /// `resumed_at`: the simulated time of the checkpoint a resumed run starts from.
  explicit VtkCollections(std::optional<double> resumed_at = std::nullopt) : resumed_at_(resumed_at) {}
  /// Adds `fresh` to the collection `pvd` and writes it. A piece written again under its name,
  /// or another piece of the same part at the same time (a vtk stage right after a frame),
  /// replaces the older entry. Returns the number of entries.
  std::size_t add(const std::filesystem::path& pvd, const std::vector<vtk::CollectionEntry>& fresh);

 private:
  std::optional<double> resumed_at_;
  std::map<std::string, std::vector<vtk::CollectionEntry>> entries_;
};

/// The pieces `<directory>/<prefix>_{particles,bonds,walls,contacts}.vtp` of the current state,
/// listed in the collection at the simulated time (parts 0–3). Returns the report block.
nlohmann::json write_vtk_state(const Simulation& sim, const std::filesystem::path& out_dir, const VtkOutput& output,
                               const std::string& prefix, VtkCollections& collections);
/// The prefix of the frame written at a step: `step-0000012000`.
std::string vtk_frame_prefix(std::uint64_t step);

/// The force tables of docs/user-guide.md (`forces` stage), SI units in the column names, full
/// double precision: every touching or bonded contact (ContactForceRecord), every bond
/// (BondForceRecord).
std::string contacts_csv(const Simulation& sim);
std::string bonds_csv(const Simulation& sim);

}  // namespace dembreak
