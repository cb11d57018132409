// VTK output of a run (stage/VtkOutput.h): the pieces of a model state as ParaView XML PolyData and
// the .pvd collection listing every piece written so far in the run, as a time series, written by
// the `vtk` stage and by the frames of `[output] vtk_interval`; the force tables of the `forces`
// stage.
#include "stage/VtkOutput.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <unordered_set>

#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/Config.h"
#include "measure/ContactForces.h"
#include "stage/DamageEvents.h"
#include "vtk/VtkSnapshot.h"

namespace dembreak {

vtk::Encoding read_vtk_encoding(Config& cfg, std::string_view format_key, std::string_view compress_key) {
  vtk::Encoding e;
  e.binary = cfg.choice(format_key, "binary", {"binary", "ascii"}) == "binary";
  if (!e.binary && cfg.has(compress_key) && cfg.boolean(compress_key, false))
    cfg.fail(compress_key, fmt::format("ASCII files are not compressed; drop {} or set {} = \"binary\"", compress_key,
                                       format_key));
  e.compress = cfg.boolean(compress_key, e.binary);
  return e;
}

std::size_t VtkCollections::add(const std::filesystem::path& pvd, const std::vector<vtk::CollectionEntry>& fresh) {
  const auto [it, first] = entries_.try_emplace(pvd.lexically_normal().string());
  auto& entries = it->second;
  if (first && resumed_at_)
    // Later entries were written after the checkpoint, by the run this one continues (they are
    // written again) or by an older run into the same folder.
    for (const auto& e : vtk::read_collection(pvd))
      if (e.time <= *resumed_at_ && std::filesystem::exists(pvd.parent_path() / e.file)) entries.push_back(e);
  std::erase_if(entries, [&](const vtk::CollectionEntry& e) {
    return std::any_of(fresh.begin(), fresh.end(), [&](const vtk::CollectionEntry& f) {
      return f.file == e.file || (f.time == e.time && f.part == e.part);
    });
  });
  entries.insert(entries.end(), fresh.begin(), fresh.end());
  write_file_atomically(pvd, vtk::collection_xml(entries));
  return entries.size();
}

std::string vtk_frame_prefix(std::uint64_t step) { return fmt::format("step-{:010d}", step); }

nlohmann::json write_vtk_state(const Simulation& sim, const std::filesystem::path& out_dir, const VtkOutput& output,
                               const std::string& prefix, VtkCollections& collections) {
  const std::filesystem::path dir = out_dir / output.directory;
  std::filesystem::create_directories(dir);
  std::unordered_set<std::uint64_t> crushed_ids;
  for (const auto& e : crushing_events(sim)) crushed_ids.insert(e.particle_id);
  std::vector<std::uint8_t> crushed(sim.particles.size(), 0);
  for (std::size_t i = 0; i < crushed.size(); ++i) crushed[i] = crushed_ids.count(sim.particles.id[i]) ? 1 : 0;

  const std::filesystem::path pvd = out_dir / output.collection;
  std::vector<std::pair<const char*, vtk::PolyData>> pieces;
  pieces.emplace_back("particles", vtk::particles_polydata(sim, crushed));
  pieces.emplace_back("bonds", vtk::bonds_polydata(sim));
  pieces.emplace_back("walls", vtk::walls_polydata(sim, output.cylinder_segments));
  if (output.contacts) pieces.emplace_back("contacts", vtk::contacts_polydata(sim));
  std::vector<vtk::CollectionEntry> fresh;
  nlohmann::json files = nlohmann::json::object();
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::string file = fmt::format("{}_{}.vtp", prefix, pieces[k].first);
    write_file_atomically(dir / file, vtk::polydata_xml(pieces[k].second, output.encoding));
    const std::string relative = (dir / file).lexically_relative(pvd.parent_path()).generic_string();
    fresh.push_back({sim.time, static_cast<int>(k), relative});
    files[pieces[k].first] = (std::filesystem::path(output.directory) / file).generic_string();
  }
  const std::size_t listed = collections.add(pvd, fresh);
  nlohmann::json report{{"files", files},
                        {"collection", output.collection},
                        {"collection_entries", listed},
                        {"format", output.encoding.binary ? "binary" : "ascii"},
                        {"compressed", output.encoding.binary && output.encoding.compress},
                        {"particles", sim.particles.size()},
                        {"bond_lines", pieces[1].second.lines.size()},
                        {"bond_breaks", pieces[1].second.verts.size()}};
  if (output.contacts) report["contact_lines"] = pieces[3].second.lines.size();
  return report;
}

namespace {

/// {:.17g}: every double read back exactly.
void put(std::string& out, double v) { fmt::format_to(std::back_inserter(out), ",{:.17g}", v); }
void put(std::string& out, const Vec3& v) { fmt::format_to(std::back_inserter(out), ",{:.17g},{:.17g},{:.17g}", v.x, v.y, v.z); }

/// A CSV field: quoted when it holds a comma, a quote or a line break (a wall's name may).
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* state_name(BondState s) {
  switch (s) {
    case BondState::intact: return "intact";
    case BondState::broken_tension: return "broken_tension";
    case BondState::broken_shear: return "broken_shear";
    case BondState::removed: return "removed";
  }
  return "unknown";
}

}  // namespace

std::string contacts_csv(const Simulation& sim) {
  std::string out =
      "id_a,id_b,wall,xc_m,yc_m,zc_m,branch_x_m,branch_y_m,branch_z_m,nx,ny,nz,overlap_m,fn_N,fnx_N,fny_N,fnz_N,"
      "fs_N,fsx_N,fsy_N,fsz_N,fx_N,fy_N,fz_N,sliding,bonded\n";
  for (const ContactForceRecord& c : contact_forces(sim)) {
    // A ball–wall contact: the wall plays A (docs/model.md §0.3), so id_a is empty.
    if (c.wall == ContactForceRecord::no_wall)
      fmt::format_to(std::back_inserter(out), "{},{},", c.id_a, c.id_b);
    else
      fmt::format_to(std::back_inserter(out), ",{},{}", c.id_b, csv_field(sim.walls[c.wall].name));
    put(out, c.point);
    put(out, c.branch);
    put(out, c.normal);
    put(out, c.overlap);
    put(out, c.normal_force);
    put(out, c.normal_force_vector);
    put(out, norm(c.shear_force));
    put(out, c.shear_force);
    put(out, c.force);
    fmt::format_to(std::back_inserter(out), ",{},{}\n", c.sliding ? 1 : 0, c.bonded ? 1 : 0);
  }
  return out;
}

std::string bonds_csv(const Simulation& sim) {
  std::string out =
      "id_a,id_b,state,radius_m,xc_m,yc_m,zc_m,nx,ny,nz,fn_N,fs_N,fsx_N,fsy_N,fsz_N,mt_Nm,mtx_Nm,mty_Nm,mtz_Nm,"
      "mb_Nm,mbx_Nm,mby_Nm,mbz_Nm,sigma_max_Pa,tau_max_Pa,tensile_strength_Pa,shear_strength_Pa\n";
  for (const BondForceRecord& b : bond_forces(sim)) {
    fmt::format_to(std::back_inserter(out), "{},{},{}", b.id_a, b.id_b, state_name(b.state));
    put(out, b.radius);
    if (b.located)
      put(out, b.point);
    else
      out += ",nan,nan,nan";  // a ball of the pair was deleted (drilling)
    put(out, b.normal);
    put(out, b.normal_force);
    put(out, norm(b.shear_force));
    put(out, b.shear_force);
    put(out, b.twisting);
    put(out, b.twisting_moment);
    put(out, norm(b.bending_moment));
    put(out, b.bending_moment);
    put(out, b.sigma_max);
    put(out, b.tau_max);
    put(out, b.tensile_strength);
    put(out, b.shear_strength);
    out += '\n';
  }
  return out;
}

}  // namespace dembreak
