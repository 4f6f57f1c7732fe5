#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/safety.hpp"
#include "tentacles/session.hpp"

namespace tentacles {
namespace {

using test::prepare;
using test::with_shapes;

SessionInput at(double time, const MotionState& measured, std::optional<double> driven = std::nullopt) {
  SessionInput input;
  input.time = time;
  input.measured = measured;
  input.driven = driven;
  return input;
}

MotionState moved(const MotionState& state, double dx, double dy) {
  return {{state.pose.x + dx, state.pose.y + dy, state.pose.theta}, state.yaw_rate};
}

// An open 20 x 10 m room, the chair planner (arrival within 0.5 m), the start 16 m from the goal.
struct OpenRoom {
  std::shared_ptr<const CollisionMap> map = prepare(empty_world(20.0, 10.0, 0.05));
  PlannerConfig config = chair_planner_config();
  MotionState start{{2.0, 5.0, 0.0}, 0.0};
  Vec2 goal{18.0, 5.0};
};

TEST(SessionParams, RangesNameTheFieldAndTheValue) {
  EXPECT_NO_THROW(validate(SessionParams{}));
  auto message = [](SessionParams p) {
    try {
      validate(p);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  SessionParams p;
  p.progress_timeout = 0.0;
  EXPECT_EQ(message(p), "progress_timeout = 0: must be in (0, 10000] s");
  p = {};
  p.progress_timeout = 20000.0;
  EXPECT_EQ(message(p), "progress_timeout = 20000: must be in (0, 10000] s");
  p = {};
  p.commitment_tolerance = -0.5;
  EXPECT_EQ(message(p), "commitment_tolerance = -0.5: must be in [0, 10] m");
  p.commitment_tolerance = INFINITY;
  EXPECT_EQ(message(p), "accepted");
  p.min_commitment_length = std::nan("");
  EXPECT_EQ(message(p), "min_commitment_length = nan: must be a finite number >= 0");
}

TEST(Session, ArrivesAtTheToleranceAndNotBeyond) {
  OpenRoom room;
  const Planner planner(room.map, norma(), room.config);
  const double tolerance = room.config.arrival_tolerance;  // 0.5 m, exact in binary
  {
    // The start itself within the tolerance: arrived before any step.
    PlanningSession session(planner, room.goal, {{room.goal.x - tolerance, 5.0, 0.0}, 0.0});
    const SessionUpdate u = session.update(at(0.0, {{room.goal.x - tolerance, 5.0, 0.0}, 0.0}));
    EXPECT_EQ(u.status, SessionStatus::arrived);
    EXPECT_EQ(u.message, "the start is already within 0.5 m of the destination");
    EXPECT_EQ(session.steps(), 0);
  }
  for (const bool planning : {true, false}) {
    // Measured: exactly at the tolerance arrives, the next double beyond it plans on.
    PlanningSession session(planner, room.goal, room.start);
    EXPECT_EQ(session.update(at(0.0, room.start)).status, SessionStatus::driving);
    const double beyond = std::nextafter(room.goal.x - tolerance, 0.0);
    SessionInput far = at(1.0, {{beyond, 5.0, 0.0}, 0.0});
    far.plan = planning;
    EXPECT_EQ(session.update(far).status, SessionStatus::driving) << planning;
    SessionInput there = at(2.0, {{room.goal.x, 5.0 + tolerance, 0.0}, 0.0});
    there.plan = planning;
    const SessionUpdate u = session.update(there);
    EXPECT_EQ(u.status, SessionStatus::arrived) << planning;
    EXPECT_EQ(u.command.speed, 0.0);
    EXPECT_FALSE(u.tentacle);
  }
  // Offline: the chain ends where its last tentacle enters the arrival circle.
  const PlanResult plan = planner.plan(room.start, room.goal);
  ASSERT_EQ(plan.status, PlanStatus::arrived);
  const Pose end = plan.end_state().pose;
  // first_arrival steps at least kMinArrivalStep into the circle.
  EXPECT_LE(std::hypot(end.x - room.goal.x, end.y - room.goal.y), tolerance);
  EXPECT_GT(std::hypot(end.x - room.goal.x, end.y - room.goal.y), tolerance - kMinArrivalStep - 1e-9);
}

TEST(Session, TheProgressWindowCountsPlanningStepsOffline) {
  OpenRoom room;
  room.config.progress_window = 5;
  const Planner planner(room.map, norma(), room.config);
  constexpr int kWindow = 5;
  // A robot that never moves: the first step, then kWindow steps that bring it no nearer.
  PlanningSession session(planner, room.goal, room.start);
  for (int update = 1; update <= kWindow; ++update)
    EXPECT_EQ(session.update(at(update, room.start, 0.0)).status, SessionStatus::driving) << update;
  const SessionUpdate u = session.update(at(kWindow + 1, room.start, 0.0));
  EXPECT_EQ(u.status, SessionStatus::no_progress);
  EXPECT_EQ(u.message.rfind("no progress: 5 tentacles in a row came no nearer than 16.00 m", 0), 0u)
      << u.message;
  EXPECT_EQ(session.steps(), kWindow);

  // Coming min_progress (0.25 m) nearer restarts the window; 0.25 m exactly does not.
  PlanningSession again(planner, room.goal, room.start);
  EXPECT_EQ(again.update(at(0, room.start, 0.0)).status, SessionStatus::driving);
  EXPECT_EQ(again.update(at(1, moved(room.start, 0.25, 0.0), 0.25)).status, SessionStatus::driving);
  EXPECT_EQ(again.update(at(2, moved(room.start, 0.5 + 1e-9, 0.0), 0.25)).status, SessionStatus::driving);
  const MotionState nearer = moved(room.start, 0.5 + 1e-9, 0.0);
  int updates = 2;
  SessionStatus status = SessionStatus::driving;
  while (status == SessionStatus::driving) status = again.update(at(++updates, nearer, 0.0)).status;
  EXPECT_EQ(status, SessionStatus::no_progress);
  EXPECT_EQ(updates, 2 + kWindow);  // the window restarted at update 2
  EXPECT_EQ(again.best_distance(), 16.0 - (0.5 + 1e-9));
}

TEST(Session, TheProgressWindowIsRobotTimeOnline) {
  OpenRoom room;
  room.config.progress_window = 1;  // neither step count binds online
  room.config.max_iterations = 2;
  const Planner planner(room.map, norma(), room.config);
  SessionParams params;
  params.progress_timeout = 2.0;
  PlanningSession session(planner, room.goal, room.start, params);
  // Still for 2 s is not more than 2 s; at 2.25 s it is.
  for (double t = 0.0; t <= 2.0; t += 0.25)
    EXPECT_EQ(session.update(at(t, room.start)).status, SessionStatus::driving) << t;
  EXPECT_EQ(session.update(at(2.25, room.start)).status, SessionStatus::no_progress);

  PlanningSession again(planner, room.goal, room.start, params);
  EXPECT_EQ(again.update(at(0.0, room.start)).status, SessionStatus::driving);
  const MotionState nearer = moved(room.start, 0.3, 0.0);
  EXPECT_EQ(again.update(at(1.0, nearer)).status, SessionStatus::driving);  // restarts at 1 s
  EXPECT_EQ(again.update(at(3.0, nearer)).status, SessionStatus::driving);
  const SessionUpdate u = again.update(at(3.25, nearer));
  EXPECT_EQ(u.status, SessionStatus::no_progress);
  EXPECT_EQ(u.message.rfind("no progress: 2.2 s without coming 0.25 m nearer than 15.70 m", 0), 0u)
      << u.message;
  // Between planning cycles the window waits.
  PlanningSession waiting(planner, room.goal, room.start, params);
  EXPECT_EQ(waiting.update(at(0.0, room.start)).status, SessionStatus::driving);
  SessionInput between = at(5.0, room.start);
  between.plan = false;
  EXPECT_EQ(waiting.update(between).status, SessionStatus::driving);
  EXPECT_EQ(waiting.steps(), 1);
}

// The first update chooses a tentacle; the second, from `s` along it with the chosen one vetoed, drives on
// along the commitment only while what is left is longer than 0 and at least min_commitment_length.
struct CommitmentCase {
  SessionUpdate first, second;
};
CommitmentCase commit_after(const Planner& planner, const OpenRoom& room, SessionParams params, double s,
                            Vec2 offset = {}) {
  PlanningSession session(planner, room.goal, room.start, params);
  CommitmentCase out;
  out.first = session.update(at(0.0, room.start));
  int calls = 0;
  const MotionState there = moved(out.first.tentacle->state_at(s), offset.x, offset.y);
  out.second = session.update(at(1.0, there, s), [&](const VelocityCommand&, const Tentacle&) {
    return ++calls > 1;  // the chosen tentacle vetoed, the commitment admitted
  });
  EXPECT_EQ(session.vetoed(), 1);
  return out;
}

TEST(Session, TheCommitmentExpiresExactlyAtItsCheckedEnd) {
  OpenRoom room;
  const Planner planner(room.map, norma(), room.config);
  SessionParams params;
  const CommitmentCase probe = commit_after(planner, room, params, 0.0);
  ASSERT_EQ(probe.first.status, SessionStatus::driving);
  const Tentacle& chosen = *probe.first.tentacle;
  const double checked = probe.first.checked_length;
  ASSERT_GT(checked, 0.5);
  const double s = checked / 3.0;

  params.min_commitment_length = checked - s;  // what is left exactly
  CommitmentCase c = commit_after(planner, room, params, s);
  ASSERT_EQ(c.second.status, SessionStatus::committed) << c.second.message;
  EXPECT_EQ(c.second.checked_length, checked - s);
  EXPECT_EQ(c.second.tentacle->length(), checked - s);
  EXPECT_EQ(c.second.command.speed, chosen.speed());
  EXPECT_EQ(c.second.command.yaw_rate, chosen.speed() * chosen.curvature());
  EXPECT_TRUE(c.second.step);

  params.min_commitment_length = std::nextafter(checked - s, INFINITY);  // a hair more than is left
  c = commit_after(planner, room, params, s);
  EXPECT_EQ(c.second.status, SessionStatus::blocked) << c.second.message;
  EXPECT_NE(c.second.message.find("left of the last feasible tentacle"), std::string::npos);
  EXPECT_EQ(c.second.command.speed, 0.0);

  params.min_commitment_length = 0.0;
  c = commit_after(planner, room, params, std::nextafter(checked, 0.0));  // just before the checked end
  EXPECT_EQ(c.second.status, SessionStatus::committed) << c.second.message;
  c = commit_after(planner, room, params, checked);  // at it: nothing left
  EXPECT_EQ(c.second.status, SessionStatus::blocked) << c.second.message;

  // The node's tolerance: 1 cm by default, the footprint's distance from the tentacle.
  c = commit_after(planner, room, params, s, {0.0, 0.005});
  EXPECT_EQ(c.second.status, SessionStatus::committed) << c.second.message;
  c = commit_after(planner, room, params, s, {0.0, 0.02});
  EXPECT_EQ(c.second.status, SessionStatus::blocked) << c.second.message;
  EXPECT_NE(c.second.message.find("0.020 m off the last feasible tentacle"), std::string::npos)
      << c.second.message;
  params.commitment_tolerance = INFINITY;
  c = commit_after(planner, room, params, s, {0.0, 0.02});
  EXPECT_EQ(c.second.status, SessionStatus::committed) << c.second.message;
}

TEST(Session, AVetoedCommandIsNeverReturned) {
  std::mt19937_64 rng(21);
  int vetoes = 0, commitments = 0, blocked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto map = prepare(test::random_small_world(rng, 20.0, 0.05, 12));
    const Planner planner(map, norma(), chair_planner_config());
    const MotionState start{{test::uniform(rng, 2, 18), test::uniform(rng, 2, 18), test::uniform(rng, -3, 3)},
                            0.0};
    const Vec2 goal{test::uniform(rng, 2, 18), test::uniform(rng, 2, 18)};
    if (planner.checker().check_pose(start.pose) != Elimination::none) continue;
    SessionParams params;
    params.progress_timeout = 30.0;
    PlanningSession session(planner, goal, start, params);
    MotionState state = start;
    struct Call {
      VelocityCommand command;
      double length;
      bool admitted;
    };
    for (int update = 0; update < 40; ++update) {
      std::vector<Call> calls;
      const SessionUpdate u =
          session.update(at(update, state), [&](const VelocityCommand& c, const Tentacle& t) {
            const bool admitted = test::uniform(rng, 0.0, 1.0) < 0.5;
            calls.push_back({c, t.length(), admitted});
            return admitted;
          });
      if (u.status == SessionStatus::driving || u.status == SessionStatus::committed) {
        ASSERT_FALSE(calls.empty());
        // What is returned is what was admitted last, and nothing was admitted before it.
        EXPECT_TRUE(calls.back().admitted);
        EXPECT_EQ(calls.back().command.speed, u.command.speed);
        EXPECT_EQ(calls.back().command.yaw_rate, u.command.yaw_rate);
        EXPECT_EQ(calls.back().length, u.tentacle->length());
        for (std::size_t k = 0; k + 1 < calls.size(); ++k) EXPECT_FALSE(calls[k].admitted);
        commitments += u.status == SessionStatus::committed;
        state = u.tentacle->state_at(0.4 * u.checked_length);
      } else {
        for (const Call& call : calls) EXPECT_FALSE(call.admitted);
        EXPECT_EQ(u.command.speed, 0.0);
        EXPECT_EQ(u.command.yaw_rate, 0.0);
        EXPECT_FALSE(u.tentacle);
        blocked += u.status == SessionStatus::blocked;
        if (is_final(u.status)) break;
      }
    }
    vetoes += session.vetoed();
  }
  EXPECT_GT(vetoes, 100);  // not vacuous
  EXPECT_GT(commitments, 20);
  EXPECT_GT(blocked, 20);
}

TEST(Session, ARefusedDestinationIsFinal) {
  OpenRoom room;
  const World world = with_shapes(empty_world(20.0, 10.0, 0.05), {Circle{{15.0, 5.0}, 1.0}});
  const Planner planner(prepare(world), norma(), room.config);
  PlanningSession session(planner, {15.0, 5.0}, room.start);
  EXPECT_EQ(session.status(), SessionStatus::destination_invalid);
  for (int update = 0; update < 3; ++update) {
    const SessionUpdate u = session.update(at(update, room.start));
    EXPECT_EQ(u.status, SessionStatus::destination_invalid);
    EXPECT_EQ(u.message, planner.check_destination({15.0, 5.0}).reason);
    EXPECT_EQ(u.command.speed, 0.0);
  }
  EXPECT_EQ(session.steps(), 0);
  EXPECT_TRUE(is_final(SessionStatus::destination_invalid));
}

TEST(Session, TheClosedLoopNeverDrivesToARefusedDestination) {
  const World world = with_shapes(empty_world(20.0, 10.0, 0.05), {Circle{{15.0, 5.0}, 1.0}});
  const Planner planner(prepare(world), norma(), chair_planner_config());
  const ClosedLoopResult r = drive_closed_loop(planner, planner.checker(), {{2.0, 5.0, 0.0}, 0.0},
                                               {15.0, 5.0}, RobotModelParams{}, ClosedLoopParams{});
  EXPECT_EQ(r.outcome, LoopOutcome::destination_invalid);
  EXPECT_EQ(r.steps, 0);
  EXPECT_LT(r.driven_length, 0.5);  // the start's motion, braked at once
  EXPECT_EQ(to_string(r.outcome), "destination_invalid");
}

TEST(Session, AnUnusableMeasurementStopsDropsTheCommitmentAndIsNotFinal) {
  OpenRoom room;
  const Planner planner(room.map, norma(), room.config);
  auto veto_chosen = [](int& calls) {
    return [&calls](const VelocityCommand&, const Tentacle&) { return ++calls > 1; };
  };
  for (const int kind : {0, 1, 2}) {
    PlanningSession session(planner, room.goal, room.start);
    const SessionUpdate first = session.update(at(0.0, room.start));
    ASSERT_EQ(first.status, SessionStatus::driving);
    SessionInput bad = at(0.5, first.tentacle->state_at(0.1), 0.1);
    std::string expected;
    if (kind == 0) {
      bad.measured.yaw_rate = 26.1;
      expected = "measured.yaw_rate = 26.1: must be in [-10, 10] rad/s";
    } else if (kind == 1) {
      bad.measured_speed = -60.0;
      expected = "measured.speed = -60: must be in [-50, 50] m/s";
    } else {
      bad.plan_from = MotionState{{NAN, 5.0, 0.0}, 0.0};
      expected = "plan_from.x = nan: must be in [-100000000, 100000000] m";
    }
    const SessionUpdate u = session.update(bad);
    EXPECT_EQ(u.status, SessionStatus::unusable_measurement);
    EXPECT_EQ(u.message, expected);
    EXPECT_EQ(u.command.speed, 0.0);
    EXPECT_FALSE(is_final(u.status));
    EXPECT_EQ(session.steps(), 1);  // no step from it
    // Between planning cycles the stop holds, and a bad measurement there is unusable too.
    SessionInput between = at(0.75, first.tentacle->state_at(0.1));
    between.plan = false;
    const SessionUpdate held = session.update(between);
    EXPECT_EQ(held.status, SessionStatus::blocked) << held.message;
    EXPECT_EQ(held.command.speed, 0.0);
    between.measured.yaw_rate = -11.0;
    EXPECT_EQ(session.update(between).status, SessionStatus::unusable_measurement);
    // The commitment is gone: with the chosen tentacle vetoed there is nothing to drive on along.
    int calls = 0;
    const SessionUpdate next =
        session.update(at(1.0, first.tentacle->state_at(0.2), 0.1), veto_chosen(calls));
    EXPECT_EQ(next.status, SessionStatus::blocked) << next.message;
    EXPECT_EQ(session.update(at(1.5, first.tentacle->state_at(0.2), 0.0)).status, SessionStatus::driving);
  }
}

TEST(Session, FinalStatusesStayFinal) {
  OpenRoom room;
  room.config.progress_window = 2;
  const Planner planner(room.map, norma(), room.config);
  // no_progress, then anything: the same answer, no step.
  PlanningSession session(planner, room.goal, room.start);
  SessionStatus status = SessionStatus::driving;
  for (int update = 0; status == SessionStatus::driving; ++update)
    status = session.update(at(update, room.start, 0.0)).status;
  ASSERT_EQ(status, SessionStatus::no_progress);
  const int steps = session.steps();
  SessionInput odd = at(10.0, {{room.goal.x, room.goal.y, 0.0}, 0.0});
  EXPECT_EQ(session.update(odd).status, SessionStatus::no_progress);
  odd.measured.yaw_rate = 30.0;
  EXPECT_EQ(session.update(odd).status, SessionStatus::no_progress);
  odd.plan = false;
  EXPECT_EQ(session.update(odd).status, SessionStatus::no_progress);
  EXPECT_EQ(session.steps(), steps);
  // arrived, then a measurement far away.
  PlanningSession arrived(planner, room.goal, room.start);
  EXPECT_EQ(arrived.update(at(0.0, {{room.goal.x - 0.1, room.goal.y, 0.0}, 0.0})).status,
            SessionStatus::arrived);
  EXPECT_EQ(arrived.update(at(1.0, room.start)).status, SessionStatus::arrived);
  EXPECT_EQ(arrived.steps(), 0);
  // Time must not go back, and stays checked.
  EXPECT_THROW(arrived.update(at(0.5, room.start)), InvalidArgument);
  EXPECT_THROW(arrived.update(at(NAN, room.start)), InvalidArgument);
}

// The loop that Planner::plan ran before the session (commit 7173b75), written against Planner::step: the
// reference that Planner::plan must still match.
PlanResult reference_plan(const Planner& planner, const MotionState& start, Vec2 destination) {
  const PlannerConfig& config = planner.config();
  PlanResult result;
  const DestinationCheck check = planner.check_destination(destination);
  if (!check.valid) {
    result.status = PlanStatus::destination_invalid;
    return result;
  }
  const double total = std::hypot(destination.x - start.pose.x, destination.y - start.pose.y);
  if (total <= config.arrival_tolerance) {
    result.status = PlanStatus::arrived;
    return result;
  }
  MotionState state = start;
  double travelled = 0.0, best = total;
  int since = 0;
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    const double distance = std::hypot(destination.x - state.pose.x, destination.y - state.pose.y);
    const double zoom = zoom_in_rate(distance, total, config.sigma);
    StepResult step = planner.step(state, destination, zoom, travelled);
    if (!step.chosen) {
      result.status = PlanStatus::all_blocked;
      result.steps.push_back(std::move(step));
      return result;
    }
    const CandidateVerdict verdict = step.verdicts[*step.chosen];
    result.segments.push_back(
        {step.tentacles[*step.chosen], verdict.checked_length, zoom, static_cast<int>(result.steps.size())});
    state = step.tentacles[*step.chosen].state_at(verdict.checked_length);
    travelled += verdict.checked_length;
    result.steps.push_back(std::move(step));
    if (verdict.arrives) {
      result.status = PlanStatus::arrived;
      return result;
    }
    if (verdict.goal_distance < best - config.min_progress) {
      best = verdict.goal_distance;
      since = 0;
    } else if (++since >= config.progress_window) {
      result.status = PlanStatus::no_progress;
      return result;
    }
  }
  result.status = PlanStatus::iteration_limit;
  return result;
}

// A loop over the session by hand, with the accessors: offline, from the end of each chosen tentacle.
PlanResult session_plan(const Planner& planner, const MotionState& start, Vec2 destination) {
  PlanResult result;
  PlanningSession session(planner, destination, start);
  MotionState state = start;
  std::optional<double> driven;
  for (double time = 0.0;;) {
    SessionUpdate u = session.update(at(time, state, driven));
    if (u.step) result.steps.push_back(std::move(*u.step));
    result.message = u.message;
    if (u.status != SessionStatus::driving) {
      EXPECT_NE(u.status, SessionStatus::committed);
      const std::map<SessionStatus, PlanStatus> statuses = {
          {SessionStatus::arrived, PlanStatus::arrived},
          {SessionStatus::blocked, PlanStatus::all_blocked},
          {SessionStatus::no_progress, PlanStatus::no_progress},
          {SessionStatus::iteration_limit, PlanStatus::iteration_limit},
          {SessionStatus::destination_invalid, PlanStatus::destination_invalid}};
      result.status = statuses.at(u.status);
      EXPECT_EQ(session.travelled(), result.length());
      return result;
    }
    result.segments.push_back({*u.tentacle, u.checked_length, u.zoom, session.steps() - 1});
    state = u.tentacle->state_at(u.checked_length);
    driven = u.checked_length;
    time += u.checked_length / u.tentacle->speed();
  }
}

void expect_same(const PlanResult& a, const PlanResult& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  ASSERT_EQ(a.segments.size(), b.segments.size()) << what;
  ASSERT_EQ(a.steps.size(), b.steps.size()) << what;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const Segment &x = a.segments[i], &y = b.segments[i];
    EXPECT_EQ(x.tentacle.index(), y.tentacle.index()) << what << " segment " << i;
    EXPECT_EQ(x.length, y.length) << what << " segment " << i;
    EXPECT_EQ(x.zoom, y.zoom) << what << " segment " << i;
    EXPECT_EQ(x.step, y.step) << what << " segment " << i;
    EXPECT_EQ(x.tentacle.start().pose.x, y.tentacle.start().pose.x) << what << " segment " << i;
    EXPECT_EQ(x.tentacle.start().pose.y, y.tentacle.start().pose.y) << what << " segment " << i;
    EXPECT_EQ(x.tentacle.start().yaw_rate, y.tentacle.start().yaw_rate) << what << " segment " << i;
  }
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].chosen, b.steps[i].chosen) << what << " step " << i;
    EXPECT_EQ(a.steps[i].status, b.steps[i].status) << what << " step " << i;
    EXPECT_EQ(a.steps[i].tally, b.steps[i].tally) << what << " step " << i;
    EXPECT_EQ(a.steps[i].zoom, b.steps[i].zoom) << what << " step " << i;
  }
}

TEST(Session, PlannerPlanIsALoopOverTheSession) {
  std::mt19937_64 rng(5);
  std::set<PlanStatus> seen;
  for (int trial = 0; trial < 60; ++trial) {
    const World world = test::random_small_world(rng, 40.0, 0.1, 25);
    PlannerConfig config;
    config.method = trial % 2 == 0 ? Method::modified : Method::classic;
    config.speed_set = std::vector<int>{0, 4, 8}[trial % 3];
    config.max_iterations = 5 + static_cast<int>(test::uniform(rng, 0.0, 60.0));
    config.progress_window = 1 + static_cast<int>(test::uniform(rng, 0.0, 8.0));
    if (trial % 5 == 1) config.max_iterations = 2;
    config.min_progress = test::uniform(rng, 0.0, 2.0);
    config.candidate_checks = trial % 4 == 0 ? CandidateChecks::all : CandidateChecks::until_chosen;
    const Planner planner(prepare(world), simulated_norma(), config);
    const MotionState start = test::random_state_in_40m_world(rng);
    Vec2 goal{test::uniform(rng, 2.0, 38.0), test::uniform(rng, 2.0, 38.0)};
    if (trial % 10 == 3) goal.x = 41.0;  // off the map
    const PlanResult plan = planner.plan(start, goal);
    const std::string what = "trial " + std::to_string(trial);
    expect_same(plan, session_plan(planner, start, goal), what);
    EXPECT_EQ(plan.message, session_plan(planner, start, goal).message) << what;
    expect_same(plan, reference_plan(planner, start, goal), what + " (reference)");
    seen.insert(plan.status);
  }
  // Every way a plan ends, over these seeds.
  std::string statuses;
  for (const PlanStatus status : seen) statuses += std::string(to_string(status)) + " ";
  EXPECT_EQ(seen.size(), 5u) << statuses;
}

// The greedy heuristic circles in front of a wall with the goal behind it. Point 7 of issue 11: no_progress
// asserted, offline on the thesis's own scale (a 40 m wall, the point robot), online at the chair's scale in
// a wall pocket that opens toward the chair, with the goal behind its back wall.
TEST(Session, NoProgressBehindAWallOffline) {
  const World world =
      with_shapes(empty_world(300.0, 200.0, 0.5), {Rectangle{{150.0, 100.0}, 3.0, 40.0, 0.0}});
  const Planner planner(prepare(world), point_robot(), PlannerConfig{});
  const PlanResult plan = planner.plan({{30.0, 100.0, 0.0}, 0.0}, {165.0, 100.0});
  EXPECT_EQ(plan.status, PlanStatus::no_progress) << plan.message;
  EXPECT_EQ(plan.message.rfind("no progress: 30 tentacles in a row came no nearer than", 0), 0u)
      << plan.message;
  // It circled: the chain turned through more than a whole turn after its best approach.
  double turned = 0.0;
  for (std::size_t i = plan.segments.size() - 30; i < plan.segments.size(); ++i) {
    const Segment& segment = plan.segments[i];
    for (double s = 0.0; s < segment.length; s += 0.1)
      turned += std::abs(segment.tentacle.state_at(std::min(s + 0.1, segment.length)).pose.theta -
                         segment.tentacle.state_at(s).pose.theta) < 1.0
                    ? std::abs(segment.tentacle.state_at(std::min(s + 0.1, segment.length)).pose.theta -
                               segment.tentacle.state_at(s).pose.theta)
                    : 0.0;
  }
  EXPECT_GT(turned, 2.0 * 3.14159);
}

World pocket_world() {
  return with_shapes(empty_world(20.0, 12.0, 0.05),
                     {Rectangle{{12.0, 6.0}, 0.3, 6.0, 0.0}, Rectangle{{9.5, 9.0}, 5.0, 0.3, 0.0},
                      Rectangle{{9.5, 3.0}, 5.0, 0.3, 0.0}});
}

TEST(Session, NoProgressBehindAWallPocketInClosedLoop) {
  const Planner planner(prepare(pocket_world()), norma(), chair_planner_config());
  ClosedLoopParams loop;
  loop.progress_timeout = 20.0;
  loop.time_limit = 200.0;
  const ClosedLoopResult r = drive_closed_loop(planner, planner.checker(), {{3.0, 6.0, 0.0}, 0.0},
                                               {15.0, 6.0}, RobotModelParams{}, loop);
  EXPECT_EQ(r.outcome, LoopOutcome::no_progress) << to_string(r.outcome);
  EXPECT_LT(r.time, loop.time_limit);
  for (const auto& collision : r.collision) EXPECT_FALSE(collision);
}

}  // namespace
}  // namespace tentacles
