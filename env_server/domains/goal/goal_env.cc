#include "env_server/domains/goal/goal_env.h"

#include <cmath>

namespace mpdqn::domains::goal {
namespace {

// Constants (§1). Derived values are written as the reference's expressions so that they
// round exactly as in Python.
constexpr double kPi = 3.1415926535897931;
constexpr double kHalfLength = 40.0 / 2;  // 20
constexpr double kHalfWidth = 30.0 / 2;   // 15
constexpr double kHalfGoal = 14.02 / 2;   // 7.01
constexpr double kGoalDepth = 2.44;
constexpr double kGoalAreaLength = 5.5;
constexpr double kHalfGoalArea = 18.32 / 2;  // 9.16
constexpr double kCatchable = 2.0;
constexpr double kCatchProbability = 1.0;
constexpr double kKickable = 0.9 + 0.7;
constexpr double kInertiaMoment = 5.0;
constexpr double kMinPower = -100.0, kMaxPower = 100.0;
constexpr double kBallDecay = 0.94;
constexpr double kBallPowerRate = 0.027;
constexpr double kBallSize = 0.4;
constexpr double kPlayerSize = 0.9;

// Per-entity motion constants (§1).
struct Body {
  double power_rate, size, rand, accel_max, speed_max, decay;
};

constexpr Body kPlayerBody{0.006, kPlayerSize, 0.1, 1.0, 1.0, 0.4};
constexpr Body kBallBody{kBallPowerRate, kBallSize, 0.05, 2.7, 2.7, kBallDecay};

// The reference's bound(): NaN passes through.
inline double Bound(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

inline double Norm(double x, double y) { return std::sqrt(x * x + y * y); }

inline double NormAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// atan2 of (q - p).
inline double AngleBetween(const Vec2& p, const Vec2& q) {
  return std::atan2(q.y - p.y, q.x - p.x);
}

inline double Dist2(const Vec2& a, const Vec2& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

inline double Dist(const Vec2& a, const Vec2& b) { return std::sqrt(Dist2(a, b)); }

// A constant c for comparisons sqrt(d2) OP c. The correctly rounded sqrt is monotone, so when d2
// is more than 1e-6 (relative) away from c² the squared value decides exactly as the sqrt
// would; only near the boundary is the sqrt taken. Saves most sqrt latencies per sub-step.
struct Threshold {
  double c, sq_lo, sq_hi;
};
constexpr Threshold MakeThreshold(double c) { return {c, c * c * (1 - 1e-6), c * c * (1 + 1e-6)}; }

inline bool NormLess(double d2, const Threshold& t) {  // sqrt(d2) < c (false for NaN)
  if (d2 < t.sq_lo) return true;
  if (d2 > t.sq_hi) return false;
  return std::sqrt(d2) < t.c;
}
inline bool NormLessEq(double d2, const Threshold& t) {  // sqrt(d2) <= c
  if (d2 < t.sq_lo) return true;
  if (d2 > t.sq_hi) return false;
  return std::sqrt(d2) <= t.c;
}
inline bool NormGreater(double d2, const Threshold& t) {  // sqrt(d2) > c
  if (d2 > t.sq_hi) return true;
  if (d2 < t.sq_lo) return false;
  return std::sqrt(d2) > t.c;
}

constexpr Threshold kKickRange = MakeThreshold(kKickable);
constexpr Threshold kCatchRange = MakeThreshold(kCatchable);
constexpr Threshold kPlayerPlayer = MakeThreshold(kPlayerSize + kPlayerSize);
constexpr Threshold kPlayerBall = MakeThreshold(kPlayerSize + kBallSize);
constexpr Threshold kStopSpeed = MakeThreshold(0.1);

inline void Update(Vec2& pos, Vec2& vel, double decay) {
  pos.x = pos.x + vel.x;
  pos.y = pos.y + vel.y;
  vel.x = vel.x * decay;
  vel.y = vel.y * decay;
}

inline bool InArea(const Vec2& p, double left, double right, double bot, double top) {
  return left <= p.x && p.x <= right && bot <= p.y && p.y <= top;
}

inline bool InNet(const Vec2& b) {
  return InArea(b, kHalfLength, kHalfLength + kGoalDepth, -kHalfGoal, kHalfGoal);
}

inline bool InField(const Vec2& b) { return InArea(b, 0, kHalfLength, -kHalfWidth, kHalfWidth); }

// §3; the x >= 20, y < -7.01 branch keeps the reference's sign error.
double GoalDistance(const Vec2& b) {
  if (b.x < kHalfLength) {
    if (b.y < -kHalfGoal) return Norm(b.x - kHalfLength, b.y - -kHalfGoal);
    if (b.y > kHalfGoal) return Norm(b.x - kHalfLength, b.y - kHalfGoal);
    return kHalfLength - b.x;
  }
  if (b.y < -kHalfGoal) return kHalfGoal - b.y;  // QUIRK
  if (b.y > kHalfGoal) return b.y - kHalfGoal;
  return 0.0;
}

// DECOLLIDE(A, B) (§4), both angles from the positions before moving.
void Decollide(double size_a, Vec2& pa, Vec2& va, double size_b, Vec2& pb, Vec2& vb) {
  const double overlap = (size_a + size_b - Dist(pa, pb)) / 2;
  const double t1 = AngleBetween(pa, pb);
  const double t2 = AngleBetween(pb, pa);
  pa.x = pa.x + overlap * std::cos(t2);
  pa.y = pa.y + overlap * std::sin(t2);
  pb.x = pb.x + overlap * std::cos(t1);
  pb.y = pb.y + overlap * std::sin(t1);
  va.x = -va.x;
  va.y = -va.y;
  vb.x = -vb.x;
  vb.y = -vb.y;
}

// ACCELERATE (§4): three draws, in this order.
void Accelerate(RandomSource* rng, const Body& b, Vec2& vel, double power, double theta) {
  const double r = rng->Uniform(-b.rand, b.rand);
  theta = (1 + r) * theta;  // QUIRK: multiplicative angle noise
  const double m = b.rand * Norm(vel.x, vel.y);
  const double n1 = rng->Uniform(-m, m);
  const double n2 = rng->Uniform(-m, m);
  const double rate = power * b.power_rate;
  const double ax = Bound(rate * std::cos(theta) + n1, -b.accel_max, b.accel_max);
  const double ay = Bound(rate * std::sin(theta) + n2, -b.accel_max, b.accel_max);
  vel.x = Bound(vel.x + ax, -b.speed_max, b.speed_max);
  vel.y = Bound(vel.y + ay, -b.speed_max, b.speed_max);
}

}  // namespace

bool GoalEnv::CanKick() const { return NormLessEq(Dist2(s_.player_pos, s_.ball_pos), kKickRange); }

double GoalEnv::KickPower() const {
  const double angle = AngleBetween(s_.player_pos, s_.ball_pos);
  const double dir_diff = std::fabs(NormAngle(angle - s_.player_orientation));
  const double dist = Dist(s_.player_pos, s_.ball_pos);
  return 1 - 0.25 * dir_diff / kPi - 0.25 * dist / kKickable;
}

void GoalEnv::Turn(double angle) {
  const double moment = NormAngle(angle);
  const double speed = Norm(s_.player_vel.x, s_.player_vel.y);
  s_.player_orientation = s_.player_orientation + moment / (1 + kInertiaMoment * speed);
}

void GoalEnv::ToBall() {
  const double angle = AngleBetween(s_.player_pos, s_.ball_pos);
  if (!(std::fabs(NormAngle(s_.player_orientation - angle)) < kPi / 8)) {
    Turn(angle - s_.player_orientation);  // FACE(angle)
  } else if (!CanKick()) {
    Accelerate(rng_, kPlayerBody, s_.player_vel, Bound(10, kMinPower, kMaxPower),
               s_.player_orientation);  // DASH(10)
  }
}

void GoalEnv::KickTo(double tx, double ty) {
  if (!CanKick()) {
    ToBall();
    return;
  }
  const double ax = (1 - kBallDecay) * (tx - s_.player_pos.x) - s_.ball_vel.x;
  const double ay = (1 - kBallDecay) * (ty - s_.player_pos.y) - s_.ball_vel.y;
  // KICK_POWER() is evaluated twice by the reference; the state is unchanged in between.
  const double kick_power = KickPower();
  double power = Norm(ax, ay) / (kick_power * kBallPowerRate);
  const double theta = std::atan2(ay, ax);
  // KICK_TOWARDS(power, theta) -> KICK_BALL(power, theta - θp); can_kick still holds.
  const double direction = theta - s_.player_orientation;
  power = Bound(power, kMinPower, kMaxPower);
  power *= kick_power;
  Accelerate(rng_, kBallBody, s_.ball_vel, power, s_.player_orientation + direction);
}

void GoalEnv::GoalieMove() {
  const Vec2& bp = s_.ball_pos;
  const Vec2 end{bp.x + s_.ball_vel.x / (1 - kBallDecay), bp.y + s_.ball_vel.y / (1 - kBallDecay)};
  const double dx = end.x - bp.x, dy = end.y - bp.y;
  const double grad = dx != 0.0 ? dy / dx : 0.0;
  const double yint = bp.y - grad * bp.x;
  const double goal_y = grad * 40.0 / 2 + yint;
  if (end.x > kHalfLength && -kHalfGoal - kCatchable <= goal_y &&
      goal_y <= kHalfGoal + kCatchable && grad != 0.0) {
    const double grad2 = -1 / grad;
    const double yint2 = s_.goalie_pos.y - grad2 * s_.goalie_pos.x;
    const double ballx = (yint2 - yint) / (grad - grad2);
    const double bally = grad * ballx + yint;
    const double theta = AngleBetween(s_.goalie_pos, Vec2{ballx, bally});
    Accelerate(rng_, kPlayerBody, s_.goalie_vel, 20, theta);
    s_.goalie_orientation = theta;  // same positions, same angle
  } else {
    const double theta = AngleBetween(s_.goalie_pos, end);
    s_.goalie_orientation = theta;
    Accelerate(rng_, kPlayerBody, s_.goalie_vel, 8, theta);
  }
}

void GoalEnv::ResolveCollisions() {
  if (NormLess(Dist2(s_.player_pos, s_.goalie_pos), kPlayerPlayer)) {
    Decollide(kPlayerSize, s_.player_pos, s_.player_vel, kPlayerSize, s_.goalie_pos, s_.goalie_vel);
  }
  if (NormLess(Dist2(s_.player_pos, s_.ball_pos), kPlayerBall)) {
    Decollide(kPlayerSize, s_.player_pos, s_.player_vel, kBallSize, s_.ball_pos, s_.ball_vel);
  }
  if (NormLess(Dist2(s_.goalie_pos, s_.ball_pos), kPlayerBall)) {
    Decollide(kPlayerSize, s_.goalie_pos, s_.goalie_vel, kBallSize, s_.ball_pos, s_.ball_vel);
  }
}

bool GoalEnv::Substep(int action, double param, double* reward, GoalEnd* end) {
  if (action == kKickTo) {
    KickTo(param, param);  // QUIRK: target (x, x)
  } else {
    KickTo(kHalfLength + kBallSize, Bound(param, -kHalfGoal, kHalfGoal));  // SHOOT_GOAL(y)
  }
  GoalieMove();
  Update(s_.player_pos, s_.player_vel, kPlayerBody.decay);
  Update(s_.goalie_pos, s_.goalie_vel, kPlayerBody.decay);
  Update(s_.ball_pos, s_.ball_vel, kBallBody.decay);
  ResolveCollisions();
  if (InNet(s_.ball_pos)) {
    *reward = 50.0;
    *end = GoalEnd::kGoal;
    return true;
  }
  const bool catch_roll = rng_->RandomSample() <= kCatchProbability;  // QUIRK: always drawn
  const bool caught = catch_roll && NormLess(Dist2(s_.goalie_pos, s_.ball_pos), kCatchRange);
  const bool in_field = InField(s_.ball_pos);
  if (caught || !in_field) {
    *reward = -GoalDistance(s_.ball_pos);
    if (*reward == 0.0) *reward = 0.0;  // the reference's integer 0: plain +0.0
    *end = in_field ? GoalEnd::kCaught : GoalEnd::kOutOfField;
    return true;
  }
  *reward = 0.0;
  return false;
}

GoalStepResult GoalEnv::Step(int action, const double* params) {
  GoalStepResult out;
  double param;
  if (action == kKickTo) {
    out.param_clipped[0] = Bound(params[0], 0.0, 40.0);
    out.param_clipped[1] = Bound(params[1], -kHalfWidth, kHalfWidth);  // unused (QUIRK)
  } else {
    out.param_clipped[0] = Bound(params[0], -kHalfGoal, kHalfGoal);
  }
  param = out.param_clipped[0];
  ++s_.time;
  if (s_.time == kMaxTime) {
    out.reward = -GoalDistance(s_.ball_pos);
    if (out.reward == 0.0) out.reward = 0.0;
    out.terminal = true;
    out.end = GoalEnd::kTimeLimit;
    return out;
  }
  bool run = true;
  while (run) {
    ++out.substeps;
    out.terminal = Substep(action, param, &out.reward, &out.end);
    if (out.terminal) break;
    run = !CanKick();
    if (action == kKickTo) {
      const double v2 = s_.ball_vel.x * s_.ball_vel.x + s_.ball_vel.y * s_.ball_vel.y;
      run = NormGreater(v2, kStopSpeed) || run;
    } else {
      run = true;  // QUIRK: a shot runs until the episode ends
    }
  }
  return out;
}

void GoalEnv::Reset() { ResetWithPlayerY(rng_->Uniform(-kHalfWidth, kHalfWidth)); }

void GoalEnv::ResetWithPlayerY(double y0) {
  s_ = GoalState();
  s_.player_pos = Vec2{0.0, y0};
  s_.player_orientation = std::atan2(0.0 - y0, kHalfLength - 0.0);
  constexpr double kBallOffset = kKickable - 1e-12;  // just inside kick range
  s_.ball_pos = Vec2{0.0 + kBallOffset * std::cos(s_.player_orientation),
                     y0 + kBallOffset * std::sin(s_.player_orientation)};
  // KEEPER_TARGET(ball)
  const Vec2& b = s_.ball_pos;
  const double grad = -b.y / (kHalfLength - b.x);
  const double yint = b.y - grad * b.x;
  double xval;
  if (b.x < kHalfLength - kGoalAreaLength) {
    xval = b.x;
  } else if (b.y < -kHalfGoalArea) {
    xval = (-kHalfGoalArea - yint) / grad;
  } else {
    xval = (kHalfGoalArea - yint) / grad;
  }
  xval = Bound(xval, kHalfLength - kGoalAreaLength, kHalfLength);
  const double yval = Bound(grad * xval + yint, -kHalfGoalArea, kHalfGoalArea);
  s_.goalie_pos = Vec2{xval, yval};
  s_.goalie_orientation = AngleBetween(s_.goalie_pos, s_.ball_pos);
  s_.time = 0;
}

void GoalEnv::Observe14(double* f) const {
  f[0] = s_.player_pos.x;
  f[1] = s_.player_pos.y;
  f[2] = s_.player_vel.x;
  f[3] = s_.player_vel.y;
  f[4] = s_.player_orientation;
  f[5] = s_.goalie_pos.x;
  f[6] = s_.goalie_pos.y;
  f[7] = s_.goalie_vel.x;
  f[8] = s_.goalie_vel.y;
  f[9] = s_.goalie_orientation;
  f[10] = s_.ball_pos.x;
  f[11] = s_.ball_pos.y;
  f[12] = s_.ball_vel.x;
  f[13] = s_.ball_vel.y;
}

}  // namespace mpdqn::domains::goal
