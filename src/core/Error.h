#pragma once
// Error types. InputError is for anything a user can fix in a scenario or on the command line;
// its message must name the offending key (and value) and what is allowed.
#include <stdexcept>
#include <string>

namespace dembreak {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

/// A simulation that cannot go on (unstable time step, lost particles, ...).
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace dembreak
