// The selection pipeline through the public API: a custom prerequisite and a custom critic plugged into the
// Planner's constructor act as brute force and closed forms say, and the tally counts and words every reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "random_worlds.hpp"
#include "tentacles/error.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/prerequisites.hpp"
#include "tentacles/selection_tally.hpp"

namespace tentacles {
namespace {

// Forbids every tentacle whose steady curvature is positive (it turns left, counter-clockwise).
class NoLeftTurns final : public Prerequisite {
 public:
  std::string_view name() const override { return "no_left_turns"; }
  SelectionStage stage() const override { return SelectionStage::prerequisite; }
  std::vector<EliminationReason> reasons() const override { return {{"left_turn", "turning left"}}; }
  PrerequisiteVerdict check(const StepContext&, const CandidateView& candidate, StepWork&) const override {
    if (candidate.tentacle->curvature() > 0.0) return {"left_turn", 0.0};
    return {};
  }
};

// Forbids everything, at the stage it is given.
class ForbidAll final : public Prerequisite {
 public:
  explicit ForbidAll(SelectionStage stage, std::string reason = "forbidden",
                     std::string phrase = "by the test")
      : stage_(stage), reason_{std::move(reason), std::move(phrase)} {}
  std::string_view name() const override { return "forbid_all"; }
  SelectionStage stage() const override { return stage_; }
  std::vector<EliminationReason> reasons() const override { return {reason_}; }
  PrerequisiteVerdict check(const StepContext&, const CandidateView&, StepWork&) const override {
    return {reason_.name, 0.0};
  }

 private:
  SelectionStage stage_;
  EliminationReason reason_;
};

// Prefers tentacle `target`: |j - target|.
class PreferIndex final : public Critic {
 public:
  explicit PreferIndex(int target) : target_(target) {}
  std::string_view name() const override { return "prefer_index"; }
  double score(const StepContext&, const CandidateView& candidate) const override {
    return std::abs(candidate.tentacle->index() - target_);
  }

 private:
  int target_;
};

std::shared_ptr<const CollisionMap> open_map() {
  return test::prepare(empty_world(200.0, 200.0, 0.5));
}

TEST(Pipeline, ACustomPrerequisiteThatForbidsLeftTurnsLeavesTheRightOnesAndIsCountedByName) {
  std::mt19937_64 rng(71);
  int acted = 0, left_counted = 0;
  for (int trial = 0; trial < 40; ++trial) {
    auto map = test::prepare(test::random_small_world(rng, 40.0, 0.1, 30));
    PlannerConfig config;
    config.speed_set = std::uniform_int_distribution<int>(0, 8)(rng);
    config.pattern.length_scale = test::uniform(rng, 0.2, 1.0);
    config.dead_end_check = false;
    config.candidate_checks = trial % 2 ? CandidateChecks::all : CandidateChecks::until_chosen;
    const Planner plain(map, point_robot(), config);
    const Planner custom(map, point_robot(), config, {}, {std::make_shared<NoLeftTurns>()});
    const MotionState start = test::random_state_in_40m_world(rng);
    const Vec2 destination{test::uniform(rng, 0, 40), test::uniform(rng, 0, 40)};
    const double zoom = test::uniform(rng, 0.4, 1.0), travelled = test::uniform(rng, 0, 20);
    const StepResult step = custom.step(start, destination, zoom, travelled);

    // Brute force over every candidate: the sweep first, then the turn; h = 4 d_g + t_path among the rest.
    int obstacle = 0, boundary = 0, off_map = 0, left = 0, feasible = 0;
    std::optional<int> best;
    double best_cost = INFINITY;
    const std::vector<Tentacle> candidates = custom.generate(start, zoom);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const Tentacle& t = candidates[i];
      const double up_to = first_arrival(t, destination, config.arrival_tolerance).value_or(t.length());
      const Elimination swept = custom.checker().sweep(t, up_to).reason;
      obstacle += swept == Elimination::obstacle;
      boundary += swept == Elimination::boundary;
      off_map += swept == Elimination::off_map;
      if (swept != Elimination::none) continue;
      if (t.curvature() > 0.0) {
        ++left;
        continue;
      }
      ++feasible;
      const MotionState end = t.state_at(up_to);
      const double h = 4.0 * std::hypot(end.pose.x - destination.x, end.pose.y - destination.y) +
                       (travelled + up_to) / custom.speed_set().speed();
      if (h < best_cost) best_cost = h, best = static_cast<int>(i);
    }
    ASSERT_EQ(step.chosen, best) << trial;
    EXPECT_EQ(step.status, best ? StepStatus::chosen : StepStatus::all_eliminated);
    if (best) EXPECT_LE(step.tentacles[*best].curvature(), 0.0);
    if (config.candidate_checks == CandidateChecks::all || !best) {
      // Every candidate checked: the tally is the brute force's, reason by reason.
      EXPECT_EQ(step.tally.count("left_turn"), left) << trial;
      EXPECT_EQ(step.tally.count("obstacle"), obstacle) << trial;
      EXPECT_EQ(step.tally.count("boundary"), boundary) << trial;
      EXPECT_EQ(step.tally.count("off_map"), off_map) << trial;
      EXPECT_EQ(step.tally.feasible, feasible) << trial;
      left_counted += left;
    }
    for (const CandidateVerdict& v : step.verdicts)
      if (v.checked && !v.feasible && v.eliminated_by == "left_turn")
        EXPECT_GT(step.tentacles[v.index].curvature(), 0.0);
    // Where the planner without it turns left, the prerequisite moved the choice.
    const StepResult unconstrained = plain.step(start, destination, zoom, travelled);
    if (unconstrained.chosen && unconstrained.tentacles[*unconstrained.chosen].curvature() > 0.0) {
      ++acted;
      EXPECT_NE(step.chosen, unconstrained.chosen);
    } else {
      EXPECT_EQ(step.chosen, unconstrained.chosen);
    }
  }
  EXPECT_GT(acted, 5) << "the left turn was rarely the plain planner's choice: the test shows little";
  EXPECT_GT(left_counted, 100);
}

TEST(Pipeline, AStepWithEveryCandidateForbiddenReportsItByName) {
  PlannerConfig config;
  const MotionState start{{100.0, 100.0, 0.0}, 0.0};
  const Planner planner(open_map(), norma(), config, {},
                        {std::make_shared<ForbidAll>(SelectionStage::prerequisite)});
  const StepResult step = planner.step(start, {150.0, 120.0}, 1.0, 0.0);
  EXPECT_FALSE(step.chosen);
  EXPECT_EQ(step.status, StepStatus::all_eliminated);
  EXPECT_EQ(step.tally.count("forbidden"), 81);
  EXPECT_EQ(step.tally.feasible, 0);
  EXPECT_EQ(step.work.sweeps, 81) << "the footprint sweep comes first, for every candidate";
  EXPECT_EQ(
      step.tally.blocked_message(),
      "every one of the 81 tentacles is blocked (0 by obstacles, 0 by boundaries, 0 off the map, 81 by the "
      "test): stopping");
  const PlanResult plan = planner.plan(start, {150.0, 120.0});
  EXPECT_EQ(plan.status, PlanStatus::all_blocked);
  EXPECT_EQ(
      plan.message,
      "every one of the 81 tentacles is blocked at step 0 (0 by obstacles, 0 by boundaries, 0 off the map, "
      "81 by the test): stopping");

  // A look-ahead that passes every feasible one over, after the dead-end look-ahead, which finds a way on
  // from each (open ground).
  const Planner ahead(open_map(), norma(), config, {},
                      {std::make_shared<ForbidAll>(SelectionStage::look_ahead, "vetoed", "are vetoed")});
  const StepResult passed_over = ahead.step(start, {150.0, 120.0}, 1.0, 0.0);
  EXPECT_FALSE(passed_over.chosen);
  EXPECT_EQ(passed_over.status, StepStatus::all_passed_over);
  EXPECT_EQ(passed_over.tally.feasible, 81);
  EXPECT_EQ(passed_over.tally.count("vetoed"), 81);
  EXPECT_EQ(passed_over.tally.count("dead_end"), 0);
  for (const CandidateVerdict& v : passed_over.verdicts) {
    EXPECT_TRUE(v.feasible);
    EXPECT_EQ(v.eliminated_by, "vetoed");
  }
  EXPECT_EQ(passed_over.tally.blocked_message(3),
            "all 81 feasible tentacles at step 3 are vetoed, the other 0 are blocked (0 by obstacles, 0 by "
            "boundaries, 0 off the map): stopping");
}

TEST(Pipeline, ACustomCriticThatPrefersAnIndexChoosesItAsItsClosedFormSays) {
  PlannerConfig config;
  const MotionState start{{100.0, 100.0, 0.3}, 0.0};
  const Vec2 destination{20.0, 20.0};
  for (int target = 0; target < 81; target += 4) {
    const Planner planner(open_map(), point_robot(), config, {{std::make_shared<PreferIndex>(target), 1.0}});
    const StepResult step = planner.step(start, destination, 1.0, 0.0);
    ASSERT_TRUE(step.chosen);
    EXPECT_EQ(step.tentacles[*step.chosen].index(), target);
    EXPECT_EQ(step.verdicts[*step.chosen].cost, 0.0);

    // With left turns forbidden: the nearest index that does not turn left, the lower one on a tie.
    const Planner right(open_map(), point_robot(), config, {{std::make_shared<PreferIndex>(target), 1.0}},
                        {std::make_shared<NoLeftTurns>()});
    const std::vector<Tentacle> candidates = right.generate(start, 1.0);
    int expected = -1;
    for (int j = 0; j < static_cast<int>(candidates.size()); ++j)
      if (candidates[j].curvature() <= 0.0 &&
          (expected < 0 || std::abs(j - target) < std::abs(expected - target)))
        expected = j;
    const StepResult constrained = right.step(start, destination, 1.0, 0.0);
    ASSERT_TRUE(constrained.chosen);
    EXPECT_EQ(*constrained.chosen, expected) << target;
  }
}

TEST(Pipeline, RefusesPrerequisitesWithBadOrRepeatedReasons) {
  auto message = [](std::shared_ptr<const Prerequisite> prerequisite) {
    try {
      Planner(open_map(), norma(), PlannerConfig{}, {}, {std::move(prerequisite)});
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(nullptr), "prerequisites[0]: must not be null");
  EXPECT_EQ(
      message(std::make_shared<ForbidAll>(SelectionStage::prerequisite, "Left turn")),
      "prerequisite forbid_all: reasons[0].name = \"Left turn\": must be lower-case letters, digits and "
      "'_', at least one");
  EXPECT_EQ(message(std::make_shared<ForbidAll>(SelectionStage::prerequisite, "left", "")),
            "prerequisite forbid_all: reasons[0].phrase = \"\": must not be empty (reason \"left\")");
  EXPECT_EQ(message(std::make_shared<ForbidAll>(SelectionStage::look_ahead, "obstacle")),
            "prerequisite forbid_all: reasons[0].name = \"obstacle\": must be unique: another prerequisite "
            "gives it");
  EXPECT_EQ(message(std::make_shared<ForbidAll>(SelectionStage::look_ahead, "dead_end")),
            "prerequisite forbid_all: reasons[0].name = \"dead_end\": must be unique: another prerequisite "
            "gives it");
  PlannerConfig no_look_ahead;
  no_look_ahead.dead_end_check = false;
  EXPECT_NO_THROW(Planner(open_map(), norma(), no_look_ahead, {},
                          {std::make_shared<ForbidAll>(SelectionStage::look_ahead, "dead_end")}));
}

TEST(Pipeline, TheTallyWordsEveryReason) {
  SelectionTally tally;
  tally.candidates = 81;
  tally.reasons = {{{"obstacle", "by obstacles"}, SelectionStage::prerequisite, 70},
                   {{"off_map", "off the map"}, SelectionStage::prerequisite, 6},
                   {{"dead_end", "lead into dead ends"}, SelectionStage::look_ahead, 3},
                   {{"route", "leave the route"}, SelectionStage::look_ahead, 0}};
  tally.feasible = 5;
  EXPECT_EQ(tally.describe(), "70 by obstacles, 6 off the map");
  EXPECT_EQ(tally.eliminated(SelectionStage::prerequisite), 76);
  EXPECT_EQ(tally.count("route"), 0);
  EXPECT_EQ(tally.count("no such reason"), 0);
  tally.add("route");
  tally.add("route");
  EXPECT_EQ(tally.count("route"), 2);
  EXPECT_EQ(tally.eliminated(SelectionStage::look_ahead), 5);
  EXPECT_EQ(
      tally.blocked_message(),
      "all 5 feasible tentacles are passed over (3 lead into dead ends, 2 leave the route), the other 76 are "
      "blocked (70 by obstacles, 6 off the map): stopping");
  tally.reasons[3].count = 0;
  tally.feasible = 3;
  EXPECT_EQ(
      tally.blocked_message(12),
      "all 3 feasible tentacles at step 12 lead into dead ends, the other 78 are blocked (70 by obstacles, 6 "
      "off the map): stopping");
  EXPECT_THROW(tally.add("no such reason"), std::logic_error);
}

TEST(Pipeline, TheBuiltInPipelineNamesItsReasonsAsTheOutputFilesDo) {
  const Planner planner(open_map(), norma(), PlannerConfig{});
  const StepResult step = planner.step({{100.0, 100.0, 0.0}, 0.0}, {150.0, 120.0}, 1.0, 0.0);
  ASSERT_EQ(step.tally.reasons.size(), 4u);
  const char* names[] = {"obstacle", "boundary", "off_map", "dead_end"};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(step.tally.reasons[i].reason.name, names[i]);
  EXPECT_EQ(step.tally.reasons[3].stage, SelectionStage::look_ahead);
  EXPECT_EQ(step.status, StepStatus::chosen);
  EXPECT_EQ(step.tally.candidates, 81);
}

}  // namespace
}  // namespace tentacles
