#pragma once

#include <stdexcept>
#include <string>

namespace tentacles {

/// Thrown when a parameter, an index or an argument is outside its domain. The message names the field and
/// the offending value, e.g. "rotational_acceleration = -0.1: must be > 0".
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace tentacles
