// Reading the server ground truth of tests/data/hfo-real records (`gt` objects) into the
// embedded server's state, shared by the HFO parity and noise tests.
#pragma once

#include <cmath>

#include "env_server/domains/hfo/hfo_simulator.h"
#include "tests/testing/golden.h"

namespace mpdqn::testing {

// The state of a recorded cycle, with the referee as at a trial's first observation through
// HFO's API (placement two cycles earlier; untouched 2, or 0 and held if the player is within
// the kickable area).
inline domains::hfo::ServerState ServerStateFromRecord(const Struct& gt) {
  domains::hfo::ServerState s;
  const Struct& ball = Obj(gt, "ball");
  const Struct& agent = Obj(gt, "agent");
  s.time = static_cast<int>(Num(gt, "cycle"));
  s.ball_pos = {Num(ball, "x"), Num(ball, "y")};
  s.ball_vel = {Num(ball, "vx"), Num(ball, "vy")};
  s.player_pos = {Num(agent, "x"), Num(agent, "y")};
  s.player_vel = {Num(agent, "vx"), Num(agent, "vy")};
  s.body = Num(agent, "body_rad");
  s.stamina = Num(agent, "stamina");
  s.effort = Num(agent, "effort");
  s.recovery = Num(agent, "recovery");
  s.capacity = Num(agent, "capacity");
  s.collide_ball = Num(agent, "collide_ball") != 0;
  s.collide_post = Num(agent, "collide_post") != 0;
  s.trial_start = s.time - 2;
  const double dx = s.ball_pos.x - s.player_pos.x, dy = s.ball_pos.y - s.player_pos.y;
  s.held = dx * dx + dy * dy < std::pow(domains::hfo::Simulator::kKickableArea, 2);
  s.untouched = s.held ? 0 : 2;
  s.prev_ball = s.ball_pos;
  return s;
}

}  // namespace mpdqn::testing
