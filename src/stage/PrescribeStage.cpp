// The `prescribe` stage: balls held at a prescribed velocity and spin, or released.
#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "region/Region.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// Holds the selected balls at a prescribed velocity and spin (ParticleFlag::fixed_velocity: the
/// law of motion of docs/model.md §3.3 leaves them as they are), or releases them to move under
/// their forces from their current velocity and spin.
class PrescribeStage final : public Stage {
 public:
  enum class Selection { ids, id_range, box, sphere };
  Selection selection = Selection::ids;
  std::vector<std::uint64_t> ids;  ///< `ids`; `id_range` as {first, last}
  Vec3 lo{}, hi{};                 ///< box region (closed)
  SphereRegion sphere{};
  bool release = false;
  Vec3 velocity{}, spin{};

  std::string type() const override { return "prescribe"; }
  nlohmann::json run(StageContext& ctx) override {
    ParticleStore& p = ctx.sim.particles;
    std::vector<std::uint32_t> chosen;
    if (selection == Selection::ids || selection == Selection::id_range) {
      const std::vector<std::uint32_t> slot = ctx.sim.slot_of_id();
      const auto exists = [&](std::uint64_t id) {
        return id < slot.size() && slot[id] != std::numeric_limits<std::uint32_t>::max();
      };
      const auto missing = [&](std::uint64_t id, const std::string& key) {
        throw InputError(fmt::format(
            "stage '{}': {}: ball id {} does not exist (the model holds {} balls, ids up to {})", name, key, id,
            p.size(), p.next_id() == 0 ? 0 : p.next_id() - 1));
      };
      if (selection == Selection::ids) {
        for (const std::uint64_t id : ids) {
          if (!exists(id)) missing(id, "ids");
          chosen.push_back(slot[id]);
        }
      } else {
        for (std::uint64_t id = ids[0]; id <= ids[1]; ++id) {
          if (!exists(id)) missing(id, fmt::format("id_range = [{}, {}]", ids[0], ids[1]));
          chosen.push_back(slot[id]);
        }
      }
    } else {
      for (std::uint32_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const bool inside = selection == Selection::sphere ? contains(Region{sphere}, x)
                                                           : (x.x >= lo.x && x.x <= hi.x && x.y >= lo.y &&
                                                              x.y <= hi.y && x.z >= lo.z && x.z <= hi.z);
        if (inside) chosen.push_back(i);
      }
      if (chosen.empty())
        throw InputError(fmt::format("stage '{}': region: no ball has its centre in the region (the model holds {} "
                                     "balls)",
                                     name, p.size()));
    }
    const auto fixed = static_cast<std::uint8_t>(ParticleFlag::fixed_velocity);
    std::vector<std::uint64_t> chosen_ids;
    for (const std::uint32_t i : chosen) {
      if (release) {
        p.flags[i] = static_cast<std::uint8_t>(p.flags[i] & ~fixed);
      } else {
        p.flags[i] = static_cast<std::uint8_t>(p.flags[i] | fixed);
        p.velocity[i] = velocity;
        p.angular_velocity[i] = spin;
      }
      chosen_ids.push_back(p.id[i]);
    }
    std::sort(chosen_ids.begin(), chosen_ids.end());
    nlohmann::json report{{"balls", chosen_ids.size()}, {"released", release}};
    if (chosen_ids.size() <= 100) report["ids"] = chosen_ids;
    return report;
  }
};

constexpr std::array<Parameter<PrescribeStage>, 4> prescribe_parameters{{
    {vector_parameter("velocity", Dimension::velocity, "m/s", {}, Range::closed(-100.0, 100.0),
                      "the selected balls' velocity, held every cycle (without `release`)"),
     &PrescribeStage::velocity},
    {vector_parameter("spin", Dimension::rate, "1/s", {}, Range::closed(-1e6, 1e6), "… and their spin, in rad/s"),
     &PrescribeStage::spin},
    {required(vector_parameter("lo", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                               "`region` box: its lower corner …")),
     &PrescribeStage::lo},
    {required(vector_parameter("hi", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                               "… and its upper one, not below `lo`")),
     &PrescribeStage::hi},
}};

/// The selections by id (ids below 2^53, exact in a double).
constexpr std::array<ParameterInfo, 2> prescribe_id_parameters{{
    required(count_parameter("ids", Range::closed(0.0, 9007199254740992.0), {}, "the balls' ids (or `id_range`, or "
                             "`region`)")),
    required(count_parameter("id_range", Range::closed(0.0, 9007199254740992.0), {},
                             "[first, last]: the balls with ids in it (or `ids`, or `region`)")),
}};

/// The `region` sphere's.
constexpr std::array<Parameter<SphereRegion>, 2> prescribe_sphere_parameters{{
    {required(vector_parameter("centre", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                               "`region` sphere: its centre …")),
     &SphereRegion::centre},
    {required(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 10.0),
                                 "… and its radius")),
     &SphereRegion::radius},
}};

}  // namespace

std::unique_ptr<Stage> make_prescribe_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<PrescribeStage>();
  const int given = cfg.has("ids") + cfg.has("id_range") + cfg.has("region");
  if (given != 1)
    cfg.fail(cfg.has("id_range") ? "id_range" : cfg.has("region") ? "region" : "ids",
             "select the balls by exactly one of ids = [...], id_range = [first, last] or region = { ... }");
  if (cfg.has("ids")) {
    for (const std::int64_t id : read_id_list_parameter(cfg, prescribe_id_parameters[0]))
      s->ids.push_back(static_cast<std::uint64_t>(id));
    std::sort(s->ids.begin(), s->ids.end());
    s->ids.erase(std::unique(s->ids.begin(), s->ids.end()), s->ids.end());
  } else if (cfg.has("id_range")) {
    s->selection = PrescribeStage::Selection::id_range;
    const std::vector<std::int64_t> range = read_id_list_parameter(cfg, prescribe_id_parameters[1]);
    if (range.size() != 2 || range[1] < range[0])
      cfg.fail("id_range", "expected [first, last] with first <= last");
    s->ids = {static_cast<std::uint64_t>(range[0]), static_cast<std::uint64_t>(range[1])};
  } else {
    Config r = cfg.table("region");
    if (r.choice("type", "box", {"box", "sphere"}) == "box") {
      s->selection = PrescribeStage::Selection::box;
      ParameterReader read(r, prescribe_parameters, *s);
      read.vector("lo");
      read.vector("hi");
      for (int k = 0; k < 3; ++k)
        if (!(s->hi[k] >= s->lo[k]))
          r.fail("hi", fmt::format("must not be below lo on axis {} ({} < {})", "xyz"[k], s->hi[k], s->lo[k]));
    } else {
      s->selection = PrescribeStage::Selection::sphere;
      ParameterReader read(r, prescribe_sphere_parameters, s->sphere);
      read.vector("centre");
      read("radius");
    }
    r.finish();
  }
  s->release = cfg.boolean("release", false);
  if (s->release) {
    if (cfg.has("velocity") || cfg.has("spin"))
      cfg.fail(cfg.has("velocity") ? "velocity" : "spin",
               "a released ball moves on from its current velocity and spin; drop this key or release = true");
  } else {
    ParameterReader read(cfg, prescribe_parameters, *s);
    read.vector("velocity");
    read.vector("spin");
  }
  return s;
}

void describe_prescribe_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`prescribe`", prescribe_parameters);
  describe_parameters(rows, "`prescribe`", prescribe_id_parameters);
  describe_parameters(rows, "`prescribe` `region`", prescribe_sphere_parameters);
}

}  // namespace dembreak
