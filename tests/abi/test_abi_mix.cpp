// Objects compiled as C++17 (the ROS nodes) and as C++20 (the library) mix safely with this toolchain: the
// two standards see every public type of the library with the same size, alignment and member offsets, and
// the library answers a plan and a receding-horizon run made from C++17 objects exactly as from C++20 ones.
// ros/README.md ("C++17 and C++20") gives the documented side: one GCC version, libstdc++'s ABI independent
// of -std. The control struct, which holds a member only under C++20, must differ, so the comparison can
// fail.

#include <gtest/gtest.h>

#include <map>

#include "probe.hpp"

namespace tentacles_abi {
namespace {

std::map<std::string, std::size_t> by_name(const Probe& probe) {
  std::map<std::string, std::size_t> out;
  for (const Layout& entry : probe.layout) out[entry.name] = entry.value;
  return out;
}

TEST(AbiMix, TheTwoUnitsAreCompiledAsCxx17AndCxx20) {
  EXPECT_EQ(probe_cxx17().standard, 201703L);
  EXPECT_EQ(probe_cxx20().standard, 202002L);
}

TEST(AbiMix, EveryPublicTypeHasTheSameLayoutInBothStandards) {
  const auto cxx17 = by_name(probe_cxx17()), cxx20 = by_name(probe_cxx20());
  ASSERT_EQ(cxx17.size(), cxx20.size());
  ASSERT_GT(cxx17.size(), 100u);
  int compared = 0;
  for (const auto& [name, value] : cxx17) {
    if (name == "sizeof(Control)") continue;
    ASSERT_EQ(cxx20.count(name), 1u) << name;
    EXPECT_EQ(value, cxx20.at(name)) << name << " differs between C++17 and C++20";
    ++compared;
  }
  EXPECT_EQ(compared + 1, static_cast<int>(cxx17.size()));
  // The control has a member only under C++20: the comparison above would catch a library type that did.
  EXPECT_EQ(cxx17.at("sizeof(Control)") + sizeof(int), cxx20.at("sizeof(Control)"));
}

TEST(AbiMix, TheLibraryAnswersCxx17CallersAsItAnswersCxx20Ones) {
  const std::string cxx17 = probe_cxx17().answers, cxx20 = probe_cxx20().answers;
  EXPECT_EQ(cxx17, cxx20);
  // A run that did something: the plan arrived past the wall, and the session drove.
  EXPECT_EQ(cxx20.rfind("plan arrived", 0), 0u) << cxx20.substr(0, 200);
  EXPECT_NE(cxx20.find("\ndriving"), std::string::npos) << cxx20;
}

}  // namespace
}  // namespace tentacles_abi
