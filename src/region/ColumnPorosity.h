#pragma once
// The local column porosity of docs/model.md §7.3 for many columns at once: the exact column
// partition (column_partial_volume of region/Region.h) summed per column, either column by column
// over each column's neighbours or from one deposit of every particle on a global lattice. The
// crushing model's φ_c and its §6.4 recovery read it; measure/Measurement.h gives it on a model.
#include <cstdint>
#include <span>
#include <vector>

#include "core/Domain.h"
#include "core/ParticleStore.h"

namespace dembreak {

/// Porosity of the vertical column of radius `column_radius` about (x_p, y_p) of each slot,
/// spanning `column_height` (the platen separation), with the exact column partition of
/// docs/model.md §7.3 (lattice spacing `spacing`); the minimum image follows `domain`.
/// How: one column at a time over its neighbours, or every particle deposited once on the
/// lattice and each column summed from it (non-periodic x-y only); `automatic` takes the
/// deposit for many columns. On a model: local_column_porosity of measure/Measurement.h.
enum class ColumnSum : std::uint8_t { automatic, per_column, lattice };
std::vector<double> local_column_porosity(const ParticleStore& particles, const Domain& domain, double column_height,
                                          std::span<const std::uint32_t> slots, double column_radius, double spacing,
                                          ColumnSum method = ColumnSum::automatic);

}  // namespace dembreak
