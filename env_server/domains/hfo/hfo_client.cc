#include "env_server/domains/hfo/hfo_client.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mpdqn::domains::hfo {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;  // rcssserver RAD2DEG and librcsc AngleDeg::RAD2DEG
constexpr double kDeg2Rad = M_PI / 180.0;

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                             1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                             1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

double RoundSlow(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return std::strtod(buf, nullptr);
}

double Round3(double v) { return std::rint(v * 1000.0) * 0.001; }

// librcsc AngleDeg::atan2_deg.
double Atan2Deg(double y, double x) {
  return x == 0.0 && y == 0.0 ? 0.0 : std::atan2(y, x) * kRad2Deg;
}

// The feature extractor's float arithmetic (LARG/HFO feature_extractor.cpp).
float NormFeature(float val, float lo, float hi) {
  val = std::min(std::max(val, lo), hi);
  return ((val - lo) / (hi - lo)) * (1.0f - -1.0f) + -1.0f;
}
float DistFeature(float dist, float max_dist) {
  const float proximity = 1.f - std::max(0.f, std::min(1.f, dist / max_dist));
  return NormFeature(proximity, 0.f, 1.f);
}

struct Extractor {
  const WorldModel& w;
  float* out;
  float max_dist;
  int i = 0;
  void Add(float v) { out[i++] = v; }
  void Flag(bool b) { Add(b ? 1.0f : -1.0f); }
  void Ang(double deg) {
    const double rad = NormalizeAngleDeg(deg) * kDeg2Rad;
    Add(static_cast<float>(std::sin(rad)));
    Add(static_cast<float>(std::cos(rad)));
  }
  void Landmark(double lx, double ly) {
    const double dx = lx - w.pos.x, dy = ly - w.pos.y;
    Ang(NormalizeAngleDeg(Atan2Deg(dy, dx)) - w.body_deg);
    Add(DistFeature(static_cast<float>(std::sqrt(dx * dx + dy * dy)), max_dist));
  }
};

}  // namespace

double RoundTo6Digits(double x) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  const double ax = std::fabs(x);
  if (ax < 1e-15 || ax >= 1e15) return RoundSlow(x);
  int e = static_cast<int>(std::floor(std::log10(ax)));
  double y = 0.0;
  for (int tries = 0; tries < 3; ++tries) {
    const int p = 5 - e;
    y = p >= 0 ? ax * kPow10[p] : ax / kPow10[-p];
    if (y < 1e5) {
      --e;
    } else if (y >= 1e6) {
      ++e;
    } else {
      break;
    }
  }
  if (y < 1e5 || y >= 1e6) return RoundSlow(x);
  // A scaled value this close to a half may have been rounded across it by the scaling.
  if (std::fabs(y - std::floor(y) - 0.5) < 1e-6) return RoundSlow(x);
  const int p = 5 - e;
  const double m = std::rint(y);
  const double r = p >= 0 ? m / kPow10[p] : m * kPow10[-p];
  return x < 0 ? -r : r;
}

WorldModel ObserveWorld(const ServerState& s) {
  WorldModel w;
  w.pos = {RoundTo6Digits(s.player_pos.x), RoundTo6Digits(s.player_pos.y)};
  w.vel = {RoundTo6Digits(s.player_vel.x), RoundTo6Digits(s.player_vel.y)};
  w.body_deg = RoundTo6Digits(s.body * kRad2Deg);
  w.stamina = RoundTo6Digits(s.stamina);
  w.effort = RoundTo6Digits(s.effort);
  w.ball_pos = {RoundTo6Digits(s.ball_pos.x), RoundTo6Digits(s.ball_pos.y)};
  w.ball_vel = {RoundTo6Digits(s.ball_vel.x), RoundTo6Digits(s.ball_vel.y)};
  w.collide_ball = s.collide_ball;
  w.collide_post = s.collide_post;
  const double dx = w.ball_pos.x - w.pos.x, dy = w.ball_pos.y - w.pos.y;
  const double dist = std::sqrt(dx * dx + dy * dy);
  const double area = Simulator::kKickableArea;
  const bool ball_off_pitch = std::fabs(w.ball_pos.x) > 52.5 || std::fabs(w.ball_pos.y) > 34.0;
  w.kickable = dist <= area - 0.055 || (ball_off_pitch && dist < area - 0.001);
  return w;
}

Command TranslateAction(const WorldModel& w, HfoAction action, float p0, float p1,
                        bool* success) {
  Command c;  // (turn 0): the no-op
  *success = false;
  switch (action) {
    case HfoAction::kDash: {
      const double dir = 45.0 * std::rint(NormalizeAngleDeg(p1) / 45.0);
      // conserve_dash_power: power clamped to ±100, the stamina cut (librcsc's own player type
      // has extra_stamina 0) and, when the dash would exceed the top speed, the power that just
      // reaches it.
      double power = std::min(std::max(static_cast<double>(p0), -100.0), 100.0);
      const bool back = power < 0.0;
      const double required = back ? power * -2.0 : power;
      if (w.stamina < required) power = back ? w.stamina * -0.5 : w.stamina;
      const double rate = DashDirRate(dir);
      const double dash_rate = Simulator::kDashPowerRate * w.effort;
      double accel_mag = std::fabs(power * rate * dash_rate);
      const double accel_angle = NormalizeAngleDeg(w.body_deg + (back ? dir + 180.0 : dir));
      const double th = accel_angle * kDeg2Rad;
      const double mx = w.vel.x + accel_mag * std::cos(th), my = w.vel.y + accel_mag * std::sin(th);
      const double max2 = Simulator::kPlayerSpeedMax * Simulator::kPlayerSpeedMax;
      if (mx * mx + my * my > max2 + 0.0001) {
        // The velocity in the acceleration's frame; dash just up to the top speed.
        const double cos_th = std::cos(-th), sin_th = std::sin(-th);
        const double rx = w.vel.x * cos_th - w.vel.y * sin_th;
        const double ry = w.vel.x * sin_th + w.vel.y * cos_th;
        accel_mag = std::sqrt(max2 - ry * ry) - rx;
      }
      power = accel_mag / dash_rate / rate;
      if (back) power *= -1.0;
      power = std::min(std::max(power, -100.0), 100.0);
      c.kind = Command::kDash;
      c.a = RoundTo6Digits(Round3(power));
      c.b = dir;
      *success = true;
      break;
    }
    case HfoAction::kTurn: {
      const double speed = std::sqrt(w.vel.x * w.vel.x + w.vel.y * w.vel.y);
      double moment = NormalizeAngleDeg(p0);
      moment *= (1.0 + (speed * Simulator::kInertiaMoment));
      moment = std::min(std::max(moment, -180.0), 180.0);
      c.a = RoundTo6Digits(Round3(moment));
      *success = true;
      break;
    }
    case HfoAction::kKick: {
      if (!w.kickable) break;  // not sent: the body command is (turn 0)
      double power = p0;
      if (power > 100.0 + 0.01) power = 100.0;
      if (power < 0.0) power = 0.0;
      c.kind = Command::kKick;
      c.a = RoundTo6Digits(Round3(power));
      c.b = RoundTo6Digits(NormalizeAngleDeg(p1));
      *success = true;
      break;
    }
    case HfoAction::kNoop:
      break;
  }
  return c;
}

void ExtractFeatures(const WorldModel& w, bool last_action_success, FeatureVariant variant,
                     float* features) {
  // The extractor's float members (server_param values) and derived normalisers.
  const float half_length = 52.5f, half_width = 34.0f, width = 68.0f;
  const float goal_half_width = 14.02f / 2.0f;
  const float penalty_length = 16.5f, penalty_width = 40.32f;
  const float max_dist = variant == FeatureVariant::kA
                             ? std::sqrt(half_length * half_length + half_width * half_width)
                             : std::sqrt(half_length * half_length + width * width);
  const float oob_x = variant == FeatureVariant::kC ? static_cast<float>(1.1 * half_length)
                                                    : half_length;
  const float oob_y = variant == FeatureVariant::kC ? static_cast<float>(1.05 * width) : width;

  Extractor x{w, features, max_dist};
  x.Flag(true);  // self position valid
  x.Flag(true);  // self velocity valid
  x.Ang(w.body_deg - NormalizeAngleDeg(Atan2Deg(w.vel.y, w.vel.x)));
  x.Add(NormFeature(static_cast<float>(std::sqrt(w.vel.x * w.vel.x + w.vel.y * w.vel.y)), 0.f,
                    0.46f));
  x.Ang(w.body_deg);
  x.Add(NormFeature(static_cast<float>(w.stamina), 0.f, 8000.f));
  x.Flag(false);  // frozen
  x.Flag(w.collide_ball);
  x.Flag(false);  // collided with a player
  x.Flag(w.collide_post);
  x.Flag(w.kickable);
  const double box_x = half_length - penalty_length;
  x.Landmark(half_length, 0);
  x.Landmark(half_length, -goal_half_width);
  x.Landmark(half_length, goal_half_width);
  x.Landmark(box_x, 0);
  x.Landmark(box_x, -penalty_width / 2.);
  x.Landmark(box_x, penalty_width / 2.);
  x.Landmark(0, 0);
  x.Landmark(0, -half_width);
  x.Landmark(half_length, -half_width);
  x.Landmark(half_length, half_width);
  x.Landmark(0, half_width);
  x.Add(DistFeature(static_cast<float>(w.pos.x), oob_x));
  x.Add(DistFeature(static_cast<float>(half_length - w.pos.x), oob_x));
  x.Add(DistFeature(static_cast<float>(half_width + w.pos.y), oob_y));
  x.Add(DistFeature(static_cast<float>(half_width - w.pos.y), oob_y));
  x.Flag(true);  // ball position valid
  x.Landmark(w.ball_pos.x, w.ball_pos.y);
  x.Flag(true);  // ball velocity valid
  x.Add(NormFeature(
      static_cast<float>(std::sqrt(w.ball_vel.x * w.ball_vel.x + w.ball_vel.y * w.ball_vel.y)),
      0.f, 5.0f));
  x.Ang(Atan2Deg(w.ball_vel.y, w.ball_vel.x));
  x.Flag(last_action_success);
}

void ScoreGoalReward::Reset() { *this = ScoreGoalReward(); }

double ScoreGoalReward::Step(const float* f, bool holder_is_us, bool goal, bool terminal,
                             bool zero_terminal_deltas) {
  const double ball_prox = f[53], goal_prox = f[15];
  const double ball_dist = 1.0 - ball_prox, goal_dist = 1.0 - goal_prox;
  const double kickable = f[12];
  double ball_ang = std::acos(static_cast<double>(f[52]));
  if (f[51] < 0) ball_ang *= -1.0;
  double goal_ang = std::acos(static_cast<double>(f[14]));
  if (f[13] < 0) goal_ang *= -1.0;
  const double alpha = std::max(ball_ang, goal_ang) - std::min(ball_ang, goal_ang);
  const double ball_dist_goal = std::sqrt(std::max(
      0.0, ball_dist * ball_dist + goal_dist * goal_dist -
               2.0 * ball_dist * goal_dist * std::cos(alpha)));
  double prox_delta = 0.0, kickable_delta = 0.0, bdg_delta = 0.0;
  if (!first_step_) {
    prox_delta = ball_prox - old_ball_prox_;
    kickable_delta = kickable - old_kickable_;
    bdg_delta = ball_dist_goal - old_ball_dist_goal_;
  }
  old_ball_prox_ = ball_prox;
  old_kickable_ = kickable;
  old_ball_dist_goal_ = ball_dist_goal;
  double reward = 0.0;
  if (!first_step_) {
    if (terminal && zero_terminal_deltas) prox_delta = kickable_delta = bdg_delta = 0.0;
    // In 1v0 the holder is us or nobody, so the move-to-ball term always applies.
    double mtb = prox_delta;
    if (kickable_delta >= 1 && !got_kickable_reward_) {
      mtb += 1.0;
      got_kickable_reward_ = true;
    }
    double ktg = 0.0;
    if (holder_is_us) {
      ktg = -bdg_delta;
    } else if (got_kickable_reward_) {
      ktg = 0.2 * -bdg_delta;
    }
    reward = mtb + 3.0 * ktg + (goal ? 5.0 : 0.0);
  }
  first_step_ = false;
  return reward;
}

}  // namespace mpdqn::domains::hfo
