#include <gtest/gtest.h>

#include <random>

#include "tentacles/sweep_summary.hpp"

namespace tentacles {
namespace {

// Rows drawn at random, and the shares and spreads counted over them directly.
std::vector<SweepRow> seeded_rows(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, 99);
  std::vector<SweepRow> rows;
  for (int i = 0; i < count; ++i) {
    SweepRow r;
    r.map = i;
    r.speed_set = pick(rng) % 2 == 0 ? 0 : 4;
    r.method = pick(rng) % 2 == 0 ? Method::modified : Method::classic;
    const int status = pick(rng) % 3;
    r.status = status == 0   ? PlanStatus::arrived
               : status == 1 ? PlanStatus::all_blocked
                             : PlanStatus::no_progress;
    r.segments = pick(rng) % 4;
    r.max_deviation = 0.01 * pick(rng);
    r.max_cross_track = 0.001 * pick(rng);
    r.collided = pick(rng) % 7 == 0;
    const int outcome = pick(rng) % 4;
    r.outcome = outcome == 0   ? DriveOutcome::arrived
                : outcome == 1 ? DriveOutcome::blocked
                : outcome == 2 ? DriveOutcome::no_progress
                               : DriveOutcome::time_limit;
    r.replans = pick(rng);
    r.deviation_replans = r.replans / 3;
    r.driven_length = 0.5 * pick(rng);
    r.max_path_error = 0.002 * pick(rng);
    r.footprint_collided = pick(rng) % 5 == 0;
    rows.push_back(r);
  }
  return rows;
}

// The nearest-rank p-th percentile of a sample: the smallest value that at least p % of it do not exceed.
double nearest_rank(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  for (double v : values) {
    const auto at_most = std::count_if(values.begin(), values.end(), [&](double w) { return w <= v; });
    if (100.0 * static_cast<double>(at_most) >= p * static_cast<double>(values.size())) return v;
  }
  return 0.0;
}

TEST(SweepSummary, SharesAndSpreadsAreThoseCountedOverTheRows) {
  const std::vector<SweepRow> rows = seeded_rows(3, 400);
  const std::vector<int> sets = {0, 4, 8};
  const auto summary = summarize(rows, sets);
  const auto loop = summarize_loop(rows, sets);
  ASSERT_EQ(summary.size(), 6u);
  ASSERT_EQ(loop.size(), 6u);
  for (std::size_t i = 0; i < summary.size(); ++i) {
    const SweepSummary& s = summary[i];
    const LoopSweepSummary& l = loop[i];
    EXPECT_EQ(s.speed_set, sets[i / 2]);
    EXPECT_EQ(s.method, i % 2 == 0 ? Method::modified : Method::classic);
    EXPECT_EQ(l.speed_set, s.speed_set);
    EXPECT_EQ(l.method, s.method);
    int runs = 0, arrived = 0, blocked = 0, collided = 0, driven_arrived = 0, footprint = 0;
    double driven = 0.0, replans = 0.0;
    std::vector<double> deviations, errors;
    for (const SweepRow& r : rows) {
      if (r.speed_set != s.speed_set || r.method != s.method) continue;
      ++runs;
      arrived += r.status == PlanStatus::arrived;
      blocked += r.status == PlanStatus::all_blocked;
      collided += r.collided;
      if (r.segments > 0) deviations.push_back(r.max_deviation);
      driven_arrived += r.outcome == DriveOutcome::arrived;
      footprint += r.footprint_collided;
      driven += r.driven_length;
      replans += r.replans;
      errors.push_back(r.max_path_error);
    }
    EXPECT_EQ(s.runs, runs);
    EXPECT_EQ(l.runs, runs);
    if (runs == 0) {
      // Speed set 8 has no rows: zeros, not a division by zero.
      EXPECT_EQ(s.arrived, 0.0);
      EXPECT_EQ(l.replans_per_100m, 0.0);
      EXPECT_EQ(s.deviation.count, 0u);
      continue;
    }
    EXPECT_DOUBLE_EQ(s.arrived, static_cast<double>(arrived) / runs);
    EXPECT_DOUBLE_EQ(s.blocked, static_cast<double>(blocked) / runs);
    EXPECT_DOUBLE_EQ(s.collided, static_cast<double>(collided) / runs);
    ASSERT_EQ(s.deviation.count, deviations.size());
    EXPECT_DOUBLE_EQ(s.deviation.median, nearest_rank(deviations, 50.0));
    EXPECT_DOUBLE_EQ(s.deviation.p95, nearest_rank(deviations, 95.0));
    EXPECT_DOUBLE_EQ(s.deviation.max, *std::max_element(deviations.begin(), deviations.end()));
    EXPECT_DOUBLE_EQ(l.arrived, static_cast<double>(driven_arrived) / runs);
    EXPECT_DOUBLE_EQ(l.collided, static_cast<double>(footprint) / runs);
    EXPECT_NEAR(l.driven_length, driven, 1e-9);
    EXPECT_NEAR(l.replans_per_100m, 100.0 * replans / driven, 1e-9);
    EXPECT_DOUBLE_EQ(l.path_error.p95, nearest_rank(errors, 95.0));
    EXPECT_NEAR(l.arrived + l.blocked + l.no_progress + l.time_limit, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace tentacles
