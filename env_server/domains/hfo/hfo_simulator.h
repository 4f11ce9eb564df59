// The simulator of the 1v0 Half Field Offense task (the server half of HFO): rcssserver's physics for one player and
// the ball (commands, object update, goal posts, collisions, stamina, noise) and the HFO
// referee (placements, goal / out-of-bounds / time-outs, the one-cycle-late reset), exactly as
// docs/spec/hfo.md §1–§3 specifies. One Step() is one server cycle. Pure C++.
#pragma once

#include <deque>

#include "common/numpy_random.h"

namespace mpdqn::domains::hfo {

struct Vector2D {
  double x = 0.0, y = 0.0;
};

// HFO status codes (LARG/HFO src/common.hpp).
enum class GameStatus : int {
  kInGame = 0,
  kGoal = 1,
  kCapturedByDefense = 2,
  kOutOfBounds = 3,
  kOutOfTime = 4,
};
const char* GameStatusName(GameStatus status);

// The server and referee settings the task is launched with (spec §3.1).
struct SimulatorConfig {
  bool noise = true;           // player_rand 0.1, ball_rand 0.05, kick_rand 0.1 (else all 0)
  int frames_per_trial = 500;  // hfo_max_trial_time
  int untouched_time = 100;    // hfo_max_untouched_time
  bool offense_on_ball = false;
  // Ball placement ranges as fractions of the half length / half width.
  double ball_x_min = 0.0, ball_x_max = 0.2;
  double ball_y_min = -0.8, ball_y_max = 0.8;
};

// One body command as the server parses it (degrees; what librcsc sent, after the text
// transport's 6-significant-digit rounding).
struct Command {
  enum Kind : int { kTurn = 0, kDash = 1, kKick = 2 };
  Kind kind = kTurn;
  double a = 0.0;  // turn moment, dash power, kick power
  double b = 0.0;  // dash direction, kick direction
};

struct ServerState {
  int time = 0;
  Vector2D ball_pos, ball_vel;
  Vector2D player_pos, player_vel;
  double body = 0.0;  // committed body angle, radians
  double stamina = 8000.0, effort = 1.0, recovery = 1.0, capacity = 130600.0;
  // sense_body flags: what the player collided with during the last step.
  bool collide_ball = false, collide_post = false;
  // HFO referee.
  int trial_start = 0;   // T0: time of the last placement
  int untouched = 0;     // cycles since the player was last within the kickable area
  bool held = false;     // holder is L11 (sticky for the trial) rather than unknown
  int over_time = -1;    // time the current trial ended, -1 while it runs
  Vector2D prev_ball;        // ball position at the previous referee run
  GameStatus status = GameStatus::kInGame;  // the referee's message of this cycle
};

struct Placement {
  Vector2D ball, player;
};

class Simulator {
 public:
  // Physics noise and placements draw from two generators (spec §2.7); neither is owned.
  Simulator(const SimulatorConfig& config, RandomSource* physics, RandomSource* placement);

  const SimulatorConfig& config() const { return config_; }
  // Time 0 with a fresh placement (the trial the first gym reset burns, spec §3.4).
  void Start();
  // One cycle: apply `command` to the current state, move, collide, referee, stamina.
  GameStatus Step(const Command& command);
  // A fresh placement now, ending the running trial (the clean reset; not a server action).
  void Restart() { Reset(); }

  const ServerState& state() const { return s_; }
  void set_state(const ServerState& state) { s_ = state; }  // tests
  // Tests: the next resets use these placements instead of drawing (body angle still carried).
  void QueuePlacement(const Placement& p) { queued_.push_back(p); }

  // Simulator constants used by the client side too (spec §2.1).
  static constexpr double kBallSize = 0.085, kPlayerSize = 0.3, kKickableMargin = 0.7;
  static constexpr double kKickableArea = kPlayerSize + kKickableMargin + kBallSize;  // 1.085
  static constexpr double kStaminaMax = 8000.0, kDashPowerRate = 0.006;
  static constexpr double kInertiaMoment = 5.0, kPlayerSpeedMax = 1.05;

 private:
  void Dash(double power, double dir);
  void Turn(double moment);
  void Kick(double power, double dir);
  // MPObject::_inc for the ball (is_player false) or the player.
  void Move(Vector2D* pos, Vector2D* vel, Vector2D* acc, double size, double decay, double rand,
            double accel_max, double speed_max, bool is_player);
  void Collisions();
  void Referee();
  void Reset();
  void UpdateStamina();
  // Boost-style uniform: a zero-width interval returns its midpoint without drawing.
  double Draw(RandomSource* rng, double lo, double hi);

  SimulatorConfig config_;
  double player_rand_, ball_rand_, kick_rand_;
  RandomSource* physics_;
  RandomSource* placement_;
  ServerState s_;
  Vector2D player_acc_, ball_acc_;
  double body_pending_ = 0.0;
  std::deque<Placement> queued_;
};

// Helpers shared with the client side.
// Dash power rate for a dash direction in degrees (rcssserver Player::dash and librcsc
// ServerParam::dashDirRate: side rate 0.4, back rate 0.6, clamped to [0, 1]).
double DashDirRate(double dir);
double NormalizeAngleRad(double a);  // rcssserver normalize_angle: (-π, π]
double NormalizeAngleDeg(double a);  // librcsc AngleDeg::normalize_angle: [-180, 180]

}  // namespace mpdqn::domains::hfo
