#pragma once
// Scalar distributions for per-bond or per-grain properties, drawn from the scenario's seed.
#include <cmath>
#include <numbers>

#include "core/Random.h"

namespace dembreak {

struct Distribution {
  enum class Kind { constant, uniform, normal, weibull };
  Kind kind = Kind::constant;
  double a = 0.0;  ///< constant value; uniform lower bound (exclusive); normal and Weibull mean
  double b = 0.0;  ///< uniform upper bound (inclusive); normal standard deviation; Weibull modulus m
  double lower = 0.0;  ///< normal only: the truncation point, draws below it are redrawn

  static Distribution constant(double v) { return {Kind::constant, v, 0.0}; }

  double mean() const {
    switch (kind) {
      case Kind::uniform:
        return 0.5 * (a + b);
      default:
        return a;
    }
  }

  double draw(Random& rng) const {
    switch (kind) {
      case Kind::constant:
        return a;
      case Kind::uniform:
        return a + (b - a) * rng.uniform_open_closed();  // on (a, b]
      case Kind::normal: {
        // Box–Muller; truncated at `lower` (zero unless set) by redrawing the values below it.
        for (;;) {
          const double u1 = rng.uniform_open_closed(), u2 = rng.uniform();
          const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
          const double v = a + b * z;
          if (v >= lower) return v;
        }
      }
      case Kind::weibull: {
        // Scale from the mean: λ = mean / Γ(1 + 1/m); x = λ (−ln(1 − u))^{1/m}.
        const double scale = a / std::tgamma(1.0 + 1.0 / b);
        return scale * std::pow(-std::log(rng.uniform_open_closed()), 1.0 / b);
      }
    }
    return a;
  }
};

}  // namespace dembreak
