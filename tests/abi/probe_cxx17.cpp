// probe.inc compiled as C++17 (tests/CMakeLists.txt sets the standard of this file's target).
#include "probe.hpp"
#define TENTACLES_PROBE probe_cxx17
#include "probe.inc"
