// The agent half of the 1v0 HFO task: what librcsc and the HFO agent do between the server
// and the learner (spec §4, §6.1): the full-state world model (the server's values after the
// text transport's 6-significant-digit rounding), the command transformations of HFO's
// Dash/Turn/Kick (turn compensation, 45° dash directions, the stamina cut, the client's
// kickable rule, 0.001 rounding), the 59 low-level features and gym-soccer's shaped reward.
#pragma once

#include "env_server/domains/hfo/hfo_simulator.h"

namespace mpdqn::domains::hfo {

inline constexpr int kNumFeatures = 59;

// `x` after printing with 6 significant digits (C++ default stream formatting, %g) and parsing
// back: the nearest double to the 6-digit decimal. Exact (a fast path with an snprintf
// fallback for near-ties).
double RoundTo6Digits(double x);

// What the agent knows each cycle under full state (spec §4.0).
struct WorldModel {
  Vector2D pos, vel;
  double body_deg = 0.0;
  double stamina = 0.0, effort = 1.0;
  Vector2D ball_pos, ball_vel;
  bool collide_ball = false, collide_post = false;
  bool kickable = false;  // the client's rule (spec §4.1)
};
WorldModel ObserveWorld(const ServerState& s);

// HFO action ids as the HFO API numbers them.
enum class HfoAction : int { kDash = 0, kTurn = 1, kKick = 3, kNoop = 13 };

// The body command librcsc sends for an HFO action with its float32 parameters (dash: power,
// direction; turn: direction; kick: power, direction; degrees relative to the body), and
// whether the action counts as successful (obs[58] of the next cycle). Values are what the
// server parses from the command text.
Command TranslateAction(const WorldModel& w, HfoAction action, float p0, float p1, bool* success);

// Feature-extractor versions of LARG/HFO (spec §4.4): proximity normaliser D and the
// out-of-bounds normalisers N_x, N_y.
enum class FeatureVariant : int { kA = 0, kB = 1, kC = 2 };

// The 59 low-level features of cycle `w`; `last_action_success` is feature 58.
void ExtractFeatures(const WorldModel& w, bool last_action_success, FeatureVariant variant,
                     float* features);

// gym-soccer SoccerScoreGoal-v0's shaped reward (spec §6.1), with the per-episode state it
// keeps. Reset() at every episode start.
class ScoreGoalReward {
 public:
  void Reset();
  // `features` is the observation step() returns, `holder_is_us` the current player on ball,
  // `goal` the step's status. `zero_terminal_deltas`: Hausknecht's variant (the terminal step
  // gets only the goal bonus).
  double Step(const float* features, bool holder_is_us, bool goal, bool terminal,
              bool zero_terminal_deltas);

 private:
  bool first_step_ = true;
  bool got_kickable_reward_ = false;
  double old_ball_prox_ = 0.0, old_kickable_ = 0.0, old_ball_dist_goal_ = 0.0;
};

}  // namespace mpdqn::domains::hfo
