#include "specimen/PlacedBalls.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "core/Error.h"
#include "specimen/CsvLine.h"

namespace dembreak {

namespace {

/// Overlaps below this fraction of the radii count as touching: positions given in decimal, e.g. a
/// lattice of spacing 2R, are touching balls up to the rounding of their coordinates.
constexpr double touching_tolerance = 1e-9;

std::string point(const Vec3& x) { return fmt::format("({:.6g}, {:.6g}, {:.6g}) m", x.x, x.y, x.z); }

/// Cells of edge h over every ball (the model's and the new ones): two balls that overlap lie in
/// neighbouring cells when h ≥ R_i + R_j. Periodic axes wrap onto the cell's n_k cells.
class BallGrid {
 public:
  BallGrid(const Domain& domain, double h) : domain_(domain), h_(h) {
    for (int k = 0; k < 3; ++k) {
      const double len = domain.hi[k] - domain.lo[k];
      cells_[k] = domain.periodic[k] ? std::max<std::int64_t>(1, static_cast<std::int64_t>(len / h)) : 0;
    }
  }
  std::array<std::int64_t, 3> cell_of(const Vec3& x) const {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
      if (cells_[k] > 0) {
        const double len = domain_.hi[k] - domain_.lo[k];
        c[k] = std::clamp<std::int64_t>(
            static_cast<std::int64_t>(std::floor((x[k] - domain_.lo[k]) / len * static_cast<double>(cells_[k]))), 0,
            cells_[k] - 1);
      } else {
        c[k] = static_cast<std::int64_t>(std::floor((x[k] - domain_.lo[k]) / h_));
      }
    }
    return c;
  }
  void insert(const Vec3& x, std::uint32_t entry) { cells_of_balls_[key(cell_of(x))].push_back(entry); }
  /// Calls f(entry) for every ball in the cells around x, each cell once.
  template <class F>
  void visit_near(const Vec3& x, F&& f) const {
    const auto c = cell_of(x);
    std::vector<std::uint64_t> seen;
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          std::array<std::int64_t, 3> n{c[0] + dx, c[1] + dy, c[2] + dz};
          for (int k = 0; k < 3; ++k)
            if (cells_[k] > 0) n[k] = ((n[k] % cells_[k]) + cells_[k]) % cells_[k];
          const std::uint64_t id = key(n);
          if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
          seen.push_back(id);
          const auto it = cells_of_balls_.find(id);
          if (it == cells_of_balls_.end()) continue;
          for (const std::uint32_t e : it->second) f(e);
        }
  }

 private:
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    // 21 bits per axis: cells further apart than 2^21 along an axis share keys, which costs
    // distance tests only (every candidate is tested by its true distance).
    const auto bits = [](std::int64_t v) { return static_cast<std::uint64_t>(v) & 0x1fffff; };
    return bits(c[0]) | (bits(c[1]) << 21) | (bits(c[2]) << 42);
  }
  const Domain& domain_;
  double h_;
  std::array<std::int64_t, 3> cells_{};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_of_balls_;
};

}  // namespace

std::vector<PlacedBall> read_placed_balls(const std::filesystem::path& file, double density, double friction) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("ball file '{}': cannot open it", name));
  std::string line;
  std::getline(in, line);
  constexpr std::array<const char*, 10> known{"x", "y", "z", "radius", "vx", "vy", "vz", "wx", "wy", "wz"};
  std::array<int, 10> column{};
  column.fill(-1);
  int columns = 0;
  {
    std::stringstream header(line);
    std::string col;
    while (std::getline(header, col, ',')) {
      col = trim_blanks(col);
      const auto it = std::find(known.begin(), known.end(), col);
      if (it == known.end() || column[static_cast<std::size_t>(it - known.begin())] >= 0)
        throw InputError(
            fmt::format("ball file '{}': header '{}': column '{}' is {}; the columns are x,y,z,radius "
                        "and optionally vx,vy,vz and wx,wy,wz (SI units)",
                        name, quoted_line(line), quoted_line(col), it == known.end() ? "unknown" : "repeated"));
      column[static_cast<std::size_t>(it - known.begin())] = columns++;
    }
  }
  for (std::size_t k = 0; k < 4; ++k)
    if (column[k] < 0)
      throw InputError(
          fmt::format("ball file '{}': header '{}' has no column '{}'; the columns are x,y,z,radius and "
                      "optionally vx,vy,vz and wx,wy,wz (SI units)",
                      name, quoted_line(line), known[k]));
  for (const std::size_t first : {std::size_t{4}, std::size_t{7}}) {
    const int given = (column[first] >= 0) + (column[first + 1] >= 0) + (column[first + 2] >= 0);
    if (given != 0 && given != 3)
      throw InputError(fmt::format("ball file '{}': header '{}': give all of {},{},{} or none", name, quoted_line(line),
                                   known[first], known[first + 1], known[first + 2]));
  }
  std::vector<PlacedBall> balls;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim_blanks(line).empty()) continue;
    std::vector<double> v;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) {
      std::size_t used = 0;
      double value = 0.0;
      try {
        value = std::stod(field, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || !trim_blanks(field.substr(used)).empty() || !std::isfinite(value))
        throw InputError(fmt::format("ball file '{}':{}: '{}' is not a finite number (row '{}')", name, line_no,
                                     quoted_line(field), quoted_line(line)));
      // The magnitudes of the scenario rule (io/Config.cpp): 0 or within [1e-30, 1e30] in SI units.
      if (value != 0.0 && (std::abs(value) < 1e-30 || std::abs(value) > 1e30))
        throw InputError(
            fmt::format("ball file '{}':{}: value {} is outside the magnitudes the engine holds: 0 or "
                        "|value| in [1e-30, 1e+30] in SI units",
                        name, line_no, value));
      v.push_back(value);
    }
    if (static_cast<int>(v.size()) != columns)
      throw InputError(fmt::format("ball file '{}':{}: {} values, the header names {} columns (row '{}')", name,
                                   line_no, v.size(), columns, quoted_line(line)));
    const auto at = [&](std::size_t k) { return column[k] >= 0 ? v[static_cast<std::size_t>(column[k])] : 0.0; };
    PlacedBall b;
    b.position = {at(0), at(1), at(2)};
    b.radius = at(3);
    b.velocity = {at(4), at(5), at(6)};
    b.spin = {at(7), at(8), at(9)};
    b.density = density;
    b.friction = friction;
    b.origin = fmt::format("line {} of '{}'", line_no, name);
    if (!(b.radius > 0.0))
      throw InputError(fmt::format("ball file '{}':{}: radius {} m must be positive", name, line_no, b.radius));
    balls.push_back(std::move(b));
  }
  if (balls.empty()) throw InputError(fmt::format("ball file '{}': no balls below the header", name));
  return balls;
}

std::optional<std::string> placement_fault(const Simulation& sim, std::span<const PlacedBall> balls,
                                           bool allow_overlap) {
  const Domain& domain = sim.domain;
  const ParticleStore& p = sim.particles;
  const auto which = [&](std::size_t k) {
    return fmt::format("ball {} ({}) at {}, radius {:.6g} m,", k, balls[k].origin, point(balls[k].position),
                       balls[k].radius);
  };
  for (std::size_t k = 0; k < balls.size(); ++k) {
    const PlacedBall& b = balls[k];
    // The walls first: a ball that reaches out of a walled box is named with the wall.
    for (const Wall& w : sim.walls) {
      if (!w.within_extent(b.position)) continue;
      const double gap = w.distance(b.position);
      if (!(gap > 0.0))
        return fmt::format("{} lies behind wall '{}' (its centre is {:.6g} m on the far side)", which(k), w.name, -gap);
      if (!allow_overlap && gap < (1.0 - touching_tolerance) * b.radius)
        return fmt::format("{} overlaps wall '{}' by {:.6g} m (set allow_overlap = true to allow it)", which(k), w.name,
                           b.radius - gap);
    }
    for (int a = 0; a < 3; ++a) {
      const double x = b.position[a], lo = domain.lo[a], hi = domain.hi[a];
      if (domain.periodic[a]) {
        if (x < lo || x >= hi)
          return fmt::format("{} lies outside the periodic cell along {} [{:.6g}, {:.6g}) m", which(k), "xyz"[a], lo,
                             hi);
      } else if (x < lo || x > hi) {
        return fmt::format("{} lies outside the domain along {} [{:.6g}, {:.6g}] m", which(k), "xyz"[a], lo, hi);
      } else if (!allow_overlap &&
                 (x - (1.0 - touching_tolerance) * b.radius < lo || x + (1.0 - touching_tolerance) * b.radius > hi)) {
        return fmt::format(
            "{} reaches out of the domain along {} [{:.6g}, {:.6g}] m (set allow_overlap = true to "
            "allow it)",
            which(k), "xyz"[a], lo, hi);
      }
    }
  }
  if (allow_overlap) return std::nullopt;
  double rmax = 0.0;
  for (const double r : p.radius) rmax = std::max(rmax, r);
  for (const PlacedBall& b : balls) rmax = std::max(rmax, b.radius);
  // Entries below p.size() are the model's slots, the others new balls (entry − p.size()).
  BallGrid grid(domain, 2.0 * rmax);
  for (std::size_t i = 0; i < p.size(); ++i) grid.insert(p.position[i], static_cast<std::uint32_t>(i));
  for (std::size_t k = 0; k < balls.size(); ++k) {
    const PlacedBall& b = balls[k];
    std::optional<std::string> fault;
    double worst = 0.0;
    grid.visit_near(b.position, [&](std::uint32_t e) {
      const bool old = e < p.size();
      const Vec3 x = old ? p.position[e] : balls[e - p.size()].position;
      const double r = old ? p.radius[e] : balls[e - p.size()].radius;
      Vec3 d = x - b.position;
      domain.minimum_image(d);
      const double overlap = b.radius + r - norm(d);
      // The largest overlap names the neighbour, so that the message does not depend on the order
      // of the cells.
      if (!(overlap > touching_tolerance * (b.radius + r) && overlap > worst)) return;
      worst = overlap;
      fault = old ? fmt::format("{} overlaps ball id {} at {}, radius {:.6g} m, by {:.6g} m", which(k), p.id[e],
                                point(x), r, overlap)
                  : fmt::format("{} overlaps ball {} of this stage ({}) at {}, radius {:.6g} m, by {:.6g} m", which(k),
                                e - p.size(), balls[e - p.size()].origin, point(x), r, overlap);
    });
    if (fault) return *fault + " (move it, or set allow_overlap = true to allow it)";
    grid.insert(b.position, static_cast<std::uint32_t>(p.size() + k));
  }
  return std::nullopt;
}

void place_balls(Simulation& sim, std::span<const PlacedBall> balls) {
  for (const PlacedBall& b : balls) {
    ParticleInit init;
    init.position = b.position;
    init.radius = b.radius;
    init.density = b.density;
    init.velocity = b.velocity;
    init.angular_velocity = b.spin;
    init.friction = b.friction;
    sim.particles.add(init, sim.integration.density_scale);
  }
  sim.request_rebuild();
  sim.update_time_step();
}

}  // namespace dembreak
