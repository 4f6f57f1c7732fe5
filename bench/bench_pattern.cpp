#include <benchmark/benchmark.h>

#include "tentacles/pattern.hpp"
#include "tentacles/robot.hpp"

namespace {

using namespace tentacles;

// One whole modified pattern: 81 tentacles from a turning start, sampled every 0.02 m (50 cells/m).
void BM_ModifiedPattern(benchmark::State& state) {
  const PatternParams params;
  const int k = static_cast<int>(state.range(0));
  const SpeedSet set(params, k);
  const MotionState start{{}, set.yaw_rate(10)};
  std::size_t points = 0;
  for (auto _ : state) {
    const auto pattern = make_pattern(params, Robot{}.rotational_acceleration, Method::modified, start, k);
    points = 0;
    for (const auto& tentacle : pattern) {
      const auto samples = tentacle.sample(0.02);
      points += samples.size();
      benchmark::DoNotOptimize(samples.data());
    }
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ModifiedPattern)->ArgName("set")->Arg(0)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

// The analytic part alone: 81 tentacles with exact end states, no sampling.
void BM_ModifiedPatternEndStates(benchmark::State& state) {
  const PatternParams params;
  const int k = static_cast<int>(state.range(0));
  const SpeedSet set(params, k);
  const MotionState start{{}, set.yaw_rate(10)};
  for (auto _ : state) {
    auto pattern = make_pattern(params, Robot{}.rotational_acceleration, Method::modified, start, k);
    benchmark::DoNotOptimize(pattern.data());
  }
}
BENCHMARK(BM_ModifiedPatternEndStates)->ArgName("set")->Arg(0)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace
