#include "env_server/domains/hfo/hfo_simulator.h"

#include <algorithm>
#include <cmath>

namespace mpdqn::domains::hfo {
namespace {

constexpr double kPi = M_PI;
constexpr double kTwoPi = 2 * M_PI;
constexpr double kDeg2Rad = M_PI / 180.0;
constexpr double kEps = 1e-10;  // rcssserver utility.h EPS

// Pitch and goal (spec §1).
constexpr double kPitchLength = 105.0, kPitchWidth = 68.0;
constexpr double kHalfLength = kPitchLength * 0.5;
constexpr double kGoalWidth = 14.02, kGoalPostRadius = 0.06;

// Ball and player constants (spec §2.1).
constexpr double kBallDecay = 0.94, kBallSpeedMax = 3.0, kBallAccelMax = 2.7;
constexpr double kPlayerDecay = 0.4, kPlayerAccelMax = 1.0;
constexpr double kKickPowerRate = 0.027;
constexpr double kExtraStamina = 50.0, kStaminaIncMax = 45.0, kStaminaCapacity = 130600.0;
constexpr double kEffortMin = 0.6, kEffortMax = 1.0, kEffortDecThr = 0.3, kEffortDec = 0.005;
constexpr double kEffortIncThr = 0.6, kEffortInc = 0.01;
constexpr double kRecoverDecThr = 0.3, kRecoverDec = 0.002, kRecoverMin = 0.5;
constexpr double kSideDashRate = 0.4, kBackDashRate = 0.6, kDashAngleStep = 45.0;

// The ten offense offsets the referee shuffles at every reset (spec §3.2).
constexpr int kOffsets[10][2] = {{-1, -1}, {-1, 1}, {1, 1},  {1, -1},  {0, 2},
                                 {0, -2},  {-2, -2}, {-2, 2}, {2, 2}, {2, -2}};

double Clamp(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }
double Norm(const Vector2D& v) { return std::sqrt(v.x * v.x + v.y * v.y); }
double Th(const Vector2D& v) { return v.x == 0.0 && v.y == 0.0 ? 0.0 : std::atan2(v.y, v.x); }
Vector2D Polar(double r, double th) { return {r * std::cos(th), r * std::sin(th)}; }
Vector2D Add(const Vector2D& a, const Vector2D& b) { return {a.x + b.x, a.y + b.y}; }
Vector2D Sub(const Vector2D& a, const Vector2D& b) { return {a.x - b.x, a.y - b.y}; }
Vector2D Scale(const Vector2D& a, double k) { return {a.x * k, a.y * k}; }
bool Same(const Vector2D& a, const Vector2D& b) { return a.x == b.x && a.y == b.y; }
double Dist2(const Vector2D& a, const Vector2D& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}
// PVector::normalize(l): *this *= l / max(r, EPS).
Vector2D Normalized(const Vector2D& v, double l) { return Scale(v, l / std::max(Norm(v), kEps)); }
// PVector::rotate(ang).
Vector2D Rotate(const Vector2D& v, double ang) {
  const double c = std::cos(ang), s = std::sin(ang);
  return {v.x * c - v.y * s, v.x * s + v.y * c};
}
// Negates the component of `v` along the direction `th` (rotate(-th), x = -x, rotate(th)).
Vector2D Reflect(const Vector2D& v, double th) {
  Vector2D r = Rotate(v, -th);
  r.x = -r.x;
  return Rotate(r, th);
}

struct Circle {
  Vector2D center;
  double radius = 0.0;
};
bool SameCircle(const Circle& a, const Circle& b) {
  return Same(a.center, b.center) && a.radius == b.radius;
}

// The post circle of the quadrant `pos` lies in (rcssserver nearestPost; 0 counts as negative).
Circle NearestPost(const Vector2D& pos, double size) {
  const double x = kHalfLength - kGoalPostRadius;
  const double y = kGoalWidth * 0.5 + kGoalPostRadius;
  return {{pos.x > 0 ? x : -x, pos.y > 0 ? y : -y}, kGoalPostRadius + size};
}

// PVector::between.
bool Between(const Vector2D& p, Vector2D begin, Vector2D end) {
  if (begin.x > end.x) std::swap(begin, end);
  if (begin.x <= p.x && p.x <= end.x) {
    return begin.y < end.y ? (begin.y <= p.y && p.y <= end.y) : (begin.y >= p.y && p.y >= end.y);
  }
  return false;
}

// Segment begin→end against a circle centred at the origin (rcssserver object.cpp intersect).
bool IntersectOrigin(const Vector2D& begin, const Vector2D& end, double radius, Vector2D* inter) {
  const double dx = end.x - begin.x, dy = end.y - begin.y;
  const double dr = std::sqrt(dx * dx + dy * dy);
  const double d = begin.x * end.y - end.x * begin.y;
  double descrim = radius * radius * dr * dr - d * d;
  if (descrim <= 0.0) return false;  // no contact, or tangent
  descrim = std::sqrt(descrim);
  const double x1 = (d * dy + dx * descrim) / (dr * dr);
  const double x2 = (d * dy - dx * descrim) / (dr * dr);
  const double y1 = (-d * dx + std::fabs(dy) * descrim) / (dr * dr);
  const double y2 = (-d * dx - std::fabs(dy) * descrim) / (dr * dr);
  Vector2D first, second;
  if (dy < 0) {
    first = {x2, y1};
    second = {x1, y2};
  } else {
    first = {x1, y1};
    second = {x2, y2};
  }
  const bool first_in = Between(first, begin, end), second_in = Between(second, begin, end);
  if (!first_in && !second_in) return false;
  if (!first_in) {
    *inter = second;
    second = first;
  } else if (!second_in) {
    *inter = first;
  } else if (Norm(Sub(begin, first)) < Norm(Sub(begin, second))) {
    *inter = first;
  } else {
    *inter = second;
    second = first;
  }
  // Tangent to the circle and moving away: not a collision.
  return !(Same(*inter, begin) && !Between(second, begin, end));
}

bool Intersect(const Vector2D& begin, const Vector2D& end, const Circle& c, Vector2D* inter) {
  if (Same(begin, end)) return false;
  if (Norm(Sub(begin, end)) < Norm(Sub(begin, c.center)) - c.radius) return false;
  if (c.center.x == 0.0 && c.center.y == 0.0) return IntersectOrigin(begin, end, c.radius, inter);
  if (!IntersectOrigin(Sub(begin, c.center), Sub(end, c.center), c.radius, inter)) return false;
  *inter = Add(*inter, c.center);
  return true;
}

}  // namespace

const char* GameStatusName(GameStatus status) {
  switch (status) {
    case GameStatus::kInGame:
      return "IN_GAME";
    case GameStatus::kGoal:
      return "GOAL";
    case GameStatus::kCapturedByDefense:
      return "CAPTURED_BY_DEFENSE";
    case GameStatus::kOutOfBounds:
      return "OUT_OF_BOUNDS";
    case GameStatus::kOutOfTime:
      return "OUT_OF_TIME";
  }
  return "UNKNOWN";
}

double DashDirRate(double dir) {
  const double rate =
      std::fabs(dir) > 90.0
          ? kBackDashRate - ((kBackDashRate - kSideDashRate) * (1.0 - (std::fabs(dir) - 90.0) / 90.0))
          : kSideDashRate + ((1.0 - kSideDashRate) * (1.0 - std::fabs(dir) / 90.0));
  return Clamp(rate, 0.0, 1.0);
}

double NormalizeAngleRad(double a) {
  if (std::fabs(a) > kTwoPi) a = std::fmod(a, kTwoPi);
  if (a < -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

double NormalizeAngleDeg(double a) {
  if (a < -360.0 || 360.0 < a) a = std::fmod(a, 360.0);
  if (a < -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

Simulator::Simulator(const SimulatorConfig& config, RandomSource* physics, RandomSource* placement)
    : config_(config),
      player_rand_(config.noise ? 0.1 : 0.0),
      ball_rand_(config.noise ? 0.05 : 0.0),
      kick_rand_(config.noise ? 0.1 : 0.0),
      physics_(physics),
      placement_(placement) {}

double Simulator::Draw(RandomSource* rng, double lo, double hi) {
  if (std::fabs(hi - lo) < kEps) return (lo + hi) * 0.5;
  return rng->Uniform(lo, hi);
}

void Simulator::Start() {
  s_ = ServerState();
  player_acc_ = ball_acc_ = Vector2D();
  Reset();
}

void Simulator::Dash(double power, double dir) {
  power = Clamp(power, -100.0, 100.0);
  dir = Clamp(dir, -180.0, 180.0);
  dir = kDashAngleStep * std::rint(dir / kDashAngleStep);
  const bool back = power < 0.0;
  double need = back ? power * -2.0 : power;
  need = std::min(need, s_.stamina + kExtraStamina);
  s_.stamina = std::max(0.0, s_.stamina - need);
  power = back ? need / -2.0 : need;
  const double eff = std::fabs(s_.effort * power * DashDirRate(dir) * kDashPowerRate);
  if (back) dir += 180.0;
  player_acc_ = Add(player_acc_, Polar(eff, NormalizeAngleRad(s_.body + dir * kDeg2Rad)));
}

void Simulator::Turn(double moment) {
  const double m = Clamp(moment, -180.0, 180.0) * kDeg2Rad;
  body_pending_ = NormalizeAngleRad(s_.body + (1.0 + Draw(physics_, -player_rand_, player_rand_)) *
                                                  m / (1.0 + kInertiaMoment * Norm(s_.player_vel)));
}

void Simulator::Kick(double power, double dir) {
  power = Clamp(power, -100.0, 100.0);
  dir = Clamp(dir, -180.0, 180.0) * kDeg2Rad;
  if (Dist2(s_.player_pos, s_.ball_pos) > std::pow(kKickableArea, 2)) return;  // kick fault
  const Vector2D rpos = Sub(s_.ball_pos, s_.player_pos);
  const double dir_diff = std::fabs(NormalizeAngleRad(Th(rpos) - s_.body));
  const double dist_ball = Norm(rpos) - kPlayerSize - kBallSize;
  const double eff_power = power * kKickPowerRate *
                           (1.0 - 0.25 * dir_diff / kPi - 0.25 * dist_ball / kKickableMargin);
  Vector2D accel = Polar(eff_power, dir + s_.body);
  const double pos_rate = 0.5 + 0.25 * (dir_diff / kPi + dist_ball / kKickableMargin);
  const double speed_rate = 0.5 + 0.5 * (Norm(s_.ball_vel) / (kBallSpeedMax * kBallDecay));
  const double max_rand = kick_rand_ * (power / 100.0) * (pos_rate + speed_rate);
  const double r = Draw(physics_, 0.0, max_rand);
  accel = Add(accel, Polar(r, Draw(physics_, -kPi, kPi)));
  ball_acc_ = Add(ball_acc_, accel);
}

void Simulator::Move(Vector2D* pos, Vector2D* vel, Vector2D* acc, double size, double decay, double rand,
                  double accel_max, double speed_max, bool is_player) {
  if (acc->x != 0.0 || acc->y != 0.0) {
    const double a = Norm(*acc);
    if (a > accel_max) *acc = Scale(*acc, accel_max / a);
    *vel = Add(*vel, *acc);
    const double v = Norm(*vel);
    if (v > speed_max) *vel = Scale(*vel, speed_max / v);
  }
  if (is_player) s_.body = body_pending_;
  // Motion noise: length U(0, rand·|v|), direction U(-π, π).
  const double max_rnd = rand * Norm(*vel);
  const double len = Draw(physics_, 0.0, max_rnd);
  *vel = Add(*vel, Polar(len, Draw(physics_, -kPi, kPi)));
  // Wind is exactly zero (wind_force 0, wind_rand 0).

  Circle post = NearestPost(*pos, size);
  while (Norm(Sub(*pos, post.center)) < post.radius) {
    Vector2D diff = Sub(*pos, post.center);
    if (diff.x == 0.0 && diff.y == 0.0) {
      diff = Polar(post.radius, Draw(physics_, -kPi, kPi));
    } else {
      diff = Normalized(diff, post.radius);
    }
    *pos = Add(post.center, diff);
    while (Norm(Sub(*pos, post.center)) < post.radius) {
      diff = Normalized(diff, Norm(diff) * 1.01);
      *pos = Add(post.center, diff);
    }
    if (vel->x != 0.0 || vel->y != 0.0) *vel = Reflect(*vel, Th(Sub(post.center, *pos)));
    post = NearestPost(*pos, size);
    if (is_player) s_.collide_post = true;
  }

  Vector2D new_pos = Add(*pos, *vel);
  Circle second_post = NearestPost(new_pos, size);
  Vector2D inter;
  bool second = false;
  while (!Same(*pos, new_pos) &&
         (Intersect(*pos, new_pos, post, &inter) ||
          (!SameCircle(post, second_post) &&
           (second = Intersect(*pos, new_pos, second_post, &inter))))) {
    *pos = inter;
    Vector2D rem = Sub(new_pos, *pos);
    const Vector2D to_center = Sub(second ? second_post.center : post.center, *pos);
    // QUIRK (spec §2.4): the server adds 180 to a radian angle for the 1e-10 nudge.
    *pos = Add(*pos, Polar(kEps, Th(to_center) + 180.0));
    rem = Reflect(rem, Th(to_center));
    new_pos = Add(*pos, rem);
    post = NearestPost(*pos, size);
    second_post = NearestPost(new_pos, size);
    *vel = Polar(Norm(*vel), Th(rem));
    second = false;
    if (is_player) s_.collide_post = true;
  }
  *pos = new_pos;
  *vel = Scale(*vel, decay);
  *acc = Vector2D();
}

void Simulator::Collisions() {
  const double min_dist = kBallSize + kPlayerSize;
  for (int pass = 0; pass < 10; ++pass) {
    if (Dist2(s_.ball_pos, s_.player_pos) >= std::pow(min_dist, 2)) break;
    s_.collide_ball = true;
    // Stadium::calcCollisionPos(ball, player) under play_on.
    const Vector2D a = s_.ball_pos, b = s_.player_pos;
    const Vector2D mid = Scale(Add(a, b), 1.0 / 2.0);
    Vector2D mid2a = Sub(a, mid), mid2b = Sub(b, mid);
    const double half = min_dist / 2.0 + kEps;
    if (Same(a, b) || (Norm(Sub(a, mid)) < kEps && Norm(Sub(b, mid)) < kEps)) {
      const double a_ang = Draw(physics_, -kPi, kPi);
      mid2a = Polar(half, a_ang);
      mid2b = Polar(half, NormalizeAngleRad(a_ang + kPi));
    } else {
      mid2a = Normalized(mid2a, half);
      mid2b = Normalized(mid2b, half);
    }
    Vector2D apos = Add(mid, mid2a), bpos = Add(mid, mid2b);
    for (int count = 0; Dist2(apos, bpos) < std::pow(min_dist, 2) && count < 10; ++count) {
      mid2a = Normalized(mid2a, Norm(mid2a) * 1.0001);
      mid2b = Normalized(mid2b, Norm(mid2b) * 1.0001);
      apos = Add(mid, mid2a);
      bpos = Add(mid, mid2b);
    }
    // One collision per object per pass: moveToCollisionPos averages a single position.
    s_.ball_pos = apos;
    s_.player_pos = bpos;
  }
  if (s_.collide_ball) {  // cleared at the start of every step
    s_.ball_vel = Scale(s_.ball_vel, -0.1);
    s_.player_vel = Scale(s_.player_vel, -0.1);
  }
}

void Simulator::Reset() {
  Placement p;
  const bool queued = !queued_.empty();
  if (queued) {
    p = queued_.front();
    queued_.pop_front();
  } else {
    auto frac = [](double v, double lo, double hi) { return std::max(std::min(v, hi), lo); };
    const double x_min = frac(config_.ball_x_min, 0.0, 1.0);
    const double x_max = std::max(frac(config_.ball_x_max, 0.0, 1.0), x_min);
    const double y_min = frac(config_.ball_y_min, -1.0, 1.0);
    const double y_max = std::max(frac(config_.ball_y_max, -1.0, 1.0), y_min);
    p.ball.x = Draw(placement_, x_min * kHalfLength, x_max * kHalfLength);
    p.ball.y = Draw(placement_, y_min / 2.0 * kPitchWidth, y_max / 2.0 * kPitchWidth);
    if (config_.offense_on_ball) {
      p.player = {p.ball.x - 0.1, p.ball.y};
    } else {
      // The first entry of a fresh shuffle of the ten offsets: a uniform one of them.
      const int k = std::min(9, static_cast<int>(placement_->RandomSample() * 10));
      double x = p.ball.x + 0.1 * kPitchLength * (Draw(placement_, 0, 1) + kOffsets[k][0]);
      double y = p.ball.y + 0.1 * kPitchLength * (Draw(placement_, 0, 1) + kOffsets[k][1]);
      p.player.x = std::min(std::max(x, -0.1), kHalfLength);
      p.player.y = std::min(std::max(y, -0.4 * kPitchWidth), 0.4 * kPitchWidth);
    }
  }
  s_.ball_pos = p.ball;
  s_.ball_vel = ball_acc_ = Vector2D();
  s_.player_pos = p.player;
  s_.player_vel = player_acc_ = Vector2D();
  // The body angle is carried over from the previous trial.
  s_.stamina = kStaminaMax;
  s_.effort = 1.0;
  s_.recovery = 1.0;
  s_.capacity = kStaminaCapacity;
  s_.untouched = 0;
  s_.held = false;
  s_.trial_start = s_.time;
  s_.prev_ball = s_.ball_pos;
  s_.over_time = -1;
  s_.status = GameStatus::kInGame;
}

void Simulator::Referee() {
  if (s_.over_time >= 0) {
    if (s_.time - s_.over_time >= 1) Reset();  // one cycle after the end
    return;
  }
  const Vector2D& now = s_.ball_pos;
  const Vector2D& prev = s_.prev_ball;
  const double line = kHalfLength + kBallSize;
  auto crossed_goal_line = [&] {
    if (prev.x == now.x) return false;
    if (std::fabs(now.x) <= line) return false;
    if (std::fabs(prev.x) > line) return false;
    if (-1 * now.x >= 0) return false;  // the right goal only
    const double half_mouth = kGoalWidth * 0.5 + kGoalPostRadius;
    if (std::fabs(prev.y) > half_mouth && std::fabs(prev.x) > kHalfLength) return false;
    const double gradient = (now.y - prev.y) / (now.x - prev.x);
    const double offset = prev.y - gradient * prev.x;
    const double y = gradient * line + offset;
    return std::fabs(y) <= half_mouth;
  };
  auto in_area = [](const Vector2D& b) {
    return b.x >= 0.0 && b.x <= kHalfLength && std::fabs(b.y) <= kPitchWidth * 0.5;
  };
  if (crossed_goal_line()) {
    s_.status = GameStatus::kGoal;
    s_.over_time = s_.time;
  } else if (!in_area(prev)) {
    s_.status = GameStatus::kOutOfBounds;
    s_.over_time = s_.time;
  } else if ((config_.untouched_time > 0 && s_.untouched > config_.untouched_time) ||
             (config_.frames_per_trial > 0 &&
              s_.time - s_.trial_start > config_.frames_per_trial)) {
    s_.status = GameStatus::kOutOfTime;
    s_.over_time = s_.time;
  } else {
    ++s_.untouched;
    if (Dist2(s_.player_pos, s_.ball_pos) < std::pow(kKickableArea, 2)) {
      s_.untouched = 0;
      s_.held = true;
    }
    s_.status = GameStatus::kInGame;
  }
  s_.prev_ball = s_.ball_pos;
}

void Simulator::UpdateStamina() {
  if (s_.stamina <= kRecoverDecThr * kStaminaMax) {
    if (s_.recovery > kRecoverMin) s_.recovery -= kRecoverDec;
    if (s_.recovery < kRecoverMin) s_.recovery = kRecoverMin;
  }
  if (s_.stamina <= kEffortDecThr * kStaminaMax) {
    if (s_.effort > kEffortMin) s_.effort -= kEffortDec;
    if (s_.effort < kEffortMin) s_.effort = kEffortMin;
  }
  if (s_.stamina >= kEffortIncThr * kStaminaMax && s_.effort < kEffortMax) {
    s_.effort += kEffortInc;
    if (s_.effort > kEffortMax) s_.effort = kEffortMax;
  }
  double inc = std::min(s_.recovery * kStaminaIncMax, kStaminaMax - s_.stamina);
  if (inc > s_.capacity) inc = s_.capacity;
  s_.stamina += inc;
  if (s_.stamina > kStaminaMax) s_.stamina = kStaminaMax;
  s_.capacity = std::max(0.0, s_.capacity - inc);
}

GameStatus Simulator::Step(const Command& command) {
  s_.collide_ball = s_.collide_post = false;
  body_pending_ = s_.body;
  switch (command.kind) {
    case Command::kDash:
      Dash(command.a, command.b);
      break;
    case Command::kTurn:
      Turn(command.a);
      break;
    case Command::kKick:
      Kick(command.a, command.b);
      break;
  }
  // Object order has no physical effect; the ball moves first.
  Move(&s_.ball_pos, &s_.ball_vel, &ball_acc_, kBallSize, kBallDecay, ball_rand_, kBallAccelMax,
       kBallSpeedMax, false);
  Move(&s_.player_pos, &s_.player_vel, &player_acc_, kPlayerSize, kPlayerDecay, player_rand_,
       kPlayerAccelMax, kPlayerSpeedMax, true);
  Collisions();
  ++s_.time;
  Referee();
  UpdateStamina();
  return s_.status;
}

}  // namespace mpdqn::domains::hfo
