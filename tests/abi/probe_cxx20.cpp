// probe.inc compiled as C++20 (tests/CMakeLists.txt sets the standard of this file's target).
#include "probe.hpp"
#define TENTACLES_PROBE probe_cxx20
#include "probe.inc"
