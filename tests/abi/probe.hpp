#pragma once

// What one translation unit sees of the library: the standard it was compiled as, the size and alignment of
// the library's public types (and the member offsets of those the ROS nodes build themselves), and what the
// library (compiled as C++20) answered to a plan and a few session updates made from that unit's objects.
// probe_cxx17.cpp and probe_cxx20.cpp compile the same probe.inc as C++17 and C++20; test_abi_mix.cpp
// compares the two.

#include <cstddef>
#include <string>
#include <vector>

namespace tentacles_abi {

struct Layout {
  std::string name;   // "sizeof(tentacles::Pose)", "offsetof(tentacles::Pose, theta)", ...
  std::size_t value;  // [bytes]
};

struct Probe {
  long standard = 0;  // __cplusplus in that unit
  std::vector<Layout> layout;
  std::string answers;  // the library's results, every double printed with 17 digits
};

Probe probe_cxx17();
Probe probe_cxx20();

}  // namespace tentacles_abi
