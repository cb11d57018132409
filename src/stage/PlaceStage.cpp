// The `place` stage: balls at given positions, checked against the balls, walls and domain there.
#include <fmt/format.h>

#include <algorithm>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "specimen/PlacedBalls.h"
#include "stage/StageParameters.h"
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

/// The stage's defaults of its balls' density and friction.
constexpr std::array<ParameterInfo, 2> place_parameters{{
    default_from(quantity_parameter("density", Dimension::density, "kg/m3", Range::positive(),
                                    Range::closed(500.0, 2e4), "the balls' density, unless a ball gives its own"),
                 "`[material]` `density`"),
    default_from(number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0),
                                  "the balls' μ, unless a ball gives its own"),
                 "`[material]` `friction`"),
}};

/// One ball of `balls`.
constexpr std::array<Parameter<PlacedBall>, 6> placed_ball_parameters{{
    {required(vector_parameter("position", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                               "its centre, inside the walls")),
     &PlacedBall::position},
    {required(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-6, 1.0),
                                 "R")),
     &PlacedBall::radius},
    {vector_parameter("velocity", Dimension::velocity, "m/s", {}, Range::closed(-100.0, 100.0),
                      "v(−Δt/2) (§3.6)"),
     &PlacedBall::velocity},
    {vector_parameter("spin", Dimension::rate, "1/s", {}, Range::closed(-1e6, 1e6), "ω(−Δt/2) in rad/s"),
     &PlacedBall::spin},
    {default_from(quantity_parameter("density", Dimension::density, "kg/m3", Range::positive(),
                                     Range::closed(500.0, 2e4), "its density"),
                  "the stage's `density`"),
     &PlacedBall::density},
    {default_from(number_parameter("friction", Range::non_negative(), Range::closed(0.0, 2.0), "its μ"),
                  "the stage's `friction`"),
     &PlacedBall::friction},
}};

}  // namespace

std::unique_ptr<Stage> make_place_stage(Config& cfg, const StageSetting& setting) {
  const MaterialDefaults& material = setting.material;
  auto s = std::make_unique<PlaceStage>();
  s->first_stage = setting.index == 0;
  const double density = read_parameter(cfg, place_parameters[0], material.density);
  const double friction = read_parameter(cfg, place_parameters[1], material.friction);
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
      ParameterReader read(b, placed_ball_parameters, ball);
      read.vector("position");
      read("radius");
      read.vector("velocity");
      read.vector("spin");
      read("density", density);
      read("friction", friction);
      ball.origin = cfg.key_path(fmt::format("balls.{}", k));
      b.finish();
      s->balls.push_back(std::move(ball));
    }
  }
  return s;
}

void describe_place_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`place`", place_parameters);
  describe_parameters(rows, "`place` `balls`", placed_ball_parameters);
}

}  // namespace dembreak
