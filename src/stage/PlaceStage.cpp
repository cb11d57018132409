// The `place` stage: balls at given positions, checked against the balls, walls and domain there.
#include <fmt/format.h>

#include <algorithm>

#include "core/Error.h"
#include "specimen/PlacedBalls.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// Balls at given positions with an initial velocity and spin (the velocity is v(−Δt/2),
/// docs/model.md §3.6), from an inline list or a CSV file.
class PlaceStage final : public Stage {
 public:
  std::vector<PlacedBall> balls;
  bool allow_overlap = false;
  /// The first stage places into the prototype model itself, so its placement is checked when
  /// the scenario is parsed; a later one only when it runs, after the stages before it.
  bool first_stage = false;

  std::string type() const override { return "place"; }
  double largest_radius() const override {
    double r = 0.0;
    for (const PlacedBall& b : balls) r = std::max(r, b.radius);
    return r;
  }
  void check_before_run(const Simulation& prototype, double) const override {
    if (!first_stage) return;
    if (const auto fault = placement_fault(prototype, balls, allow_overlap))
      throw InputError(fmt::format("stage '{}': {}", name, *fault));
  }
  nlohmann::json run(StageContext& ctx) override {
    if (const auto fault = placement_fault(ctx.sim, balls, allow_overlap))
      throw InputError(fmt::format("stage '{}': {}", name, *fault));
    const std::uint64_t first_id = ctx.sim.particles.next_id();
    place_balls(ctx.sim, balls);
    return {{"placed", balls.size()}, {"first_id", first_id}, {"last_id", first_id + balls.size() - 1}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_place_stage(Config& cfg, const StageSetting& setting) {
  const MaterialDefaults& material = setting.material;
  auto s = std::make_unique<PlaceStage>();
  s->first_stage = setting.index == 0;
  const double density = cfg.quantity("density", Dimension::density, material.density, Range::positive());
  const double friction = cfg.number("friction", material.friction, Range::non_negative());
  s->allow_overlap = cfg.boolean("allow_overlap", false);
  if (cfg.has("file") == cfg.has("balls"))
    cfg.fail(cfg.has("file") ? "file" : "balls",
             "give either balls = [{ position = [x, y, z], radius = \"1 mm\" }, ...] or file = \"balls.csv\", "
             "not both");
  if (cfg.has("file")) {
    // Relative to the scenario file (from --set: the working directory), as every input path.
    const std::string file = cfg.input_path("file", std::nullopt);
    try {
      s->balls = read_placed_balls(file, density, friction);
    } catch (const InputError& e) {
      cfg.fail("file", e.what());
    }
  } else {
    std::vector<Config> tables = cfg.array_of_tables("balls");
    if (tables.empty()) cfg.fail("balls", "is empty: give at least one ball");
    for (std::size_t k = 0; k < tables.size(); ++k) {
      Config& b = tables[k];
      PlacedBall ball;
      ball.position = b.vec3("position", Dimension::length, std::nullopt);
      ball.radius = b.quantity("radius", Dimension::length, std::nullopt, Range::positive());
      ball.velocity = b.vec3("velocity", Dimension::velocity, Vec3{});
      ball.spin = b.vec3("spin", Dimension::rate, Vec3{});
      ball.density = b.quantity("density", Dimension::density, density, Range::positive());
      ball.friction = b.number("friction", friction, Range::non_negative());
      ball.origin = cfg.key_path(fmt::format("balls.{}", k));
      b.finish();
      s->balls.push_back(std::move(ball));
    }
  }
  return s;
}

}  // namespace dembreak
