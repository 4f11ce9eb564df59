#include "env_server/domains/platform/platform_env.h"

#include <cmath>

#include "env_server/domains/wrappers.h"

namespace mpdqn::domains::platform {
namespace {

// Platform geometry (§2): x, width; every platform spans y in [0, 40].
constexpr double kPlatformX[3] = {0.0, 475.0, 985.0};
constexpr double kPlatformW[3] = {250.0, 275.0, 50.0};
constexpr double kPlatformY = 0.0;
constexpr double kPlatformH = 40.0;
constexpr double kSizeW = 20.0, kSizeH = 30.0;  // player and enemies
constexpr double kRightBound = 1035.0;
constexpr double kDt = 0.05;
constexpr double kMaxDx = 100.0, kMaxDy = 200.0, kMaxDxOn = 70.0;
constexpr double kMaxDdx = 600.0, kMaxDdy = 4000.0;
constexpr double kNoiseStd = 0.5 * 0.05;  // PLAYER_NOISE·DT = ENEMY_NOISE·DT
constexpr double kEnemySpeed = 30.0;
constexpr double kVelocityDecay = 0.99;
constexpr double kGravity = 9.8;

}  // namespace

void PlatformEnv::Reset() { s_ = PlatformState(); }

bool PlatformEnv::OnAnyPlatform() const {
  for (int p = 0; p < 3; ++p) {
    const double dx = s_.player_x - kPlatformX[p];
    if (-kSizeW <= dx && dx <= kPlatformW[p] && s_.player_y - kPlatformY == kPlatformH) return true;
  }
  return false;
}

void PlatformEnv::Accelerate(double ax, double ay) {
  ax = Clip(ax, -kMaxDdx, kMaxDdx);
  ay = Clip(ay, -kMaxDdy, kMaxDdy);
  s_.player_vx = s_.player_vx + ax * kDt;
  s_.player_vy = s_.player_vy + ay * kDt;
  s_.player_vx -= std::fabs(rng_->Normal(0.0, kNoiseStd));
  s_.player_vx = Clip(s_.player_vx, -kMaxDx, kMaxDx);
  s_.player_vy = Clip(s_.player_vy, -kMaxDy, kMaxDy);
  s_.player_vx = std::max(s_.player_vx, 0.0);
}

void PlatformEnv::JumpTo(double diffx, double dy0) {
  const double t = (2.0 * dy0) / kGravity + 1.0;
  double dx0 = diffx / t - s_.player_vx;
  dx0 = Clip(dx0, -kMaxDdx, kMaxDy - dy0);  // QUIRK: mixed-unit bounds (§5.4)
  const double nx = -std::fabs(rng_->Normal(0.0, 1.0));
  const double ny = -std::fabs(rng_->Normal(0.0, 1.0));
  Accelerate((dx0 + nx) / kDt, (dy0 + ny) / kDt);
}

void PlatformEnv::UpdateEnemy(int e) {
  const double px = kPlatformX[e];
  const double right = px + kPlatformW[e] - kSizeW;
  double& x = s_.enemy_x[e];
  double& dx = s_.enemy_dx[e];
  if (!(px < x && x < right)) dx = -dx;
  dx = dx + rng_->Normal(0.0, kNoiseStd);
  dx = Clip(dx, -kEnemySpeed, kEnemySpeed);
  x = x + dx * kDt;
  x = Clip(x, px, right);
}

bool PlatformEnv::CollidingPlatform(int p) const {
  return kPlatformX[p] - kSizeW < s_.player_x && s_.player_x < kPlatformX[p] + kPlatformW[p] &&
         kPlatformY - kSizeH < s_.player_y && s_.player_y < kPlatformY + kPlatformH;
}

bool PlatformEnv::CollidingEnemy(int e) const {
  return s_.enemy_x[e] - kSizeW < s_.player_x && s_.player_x < s_.enemy_x[e] + kSizeW &&
         s_.enemy_y[e] - kSizeH < s_.player_y && s_.player_y < s_.enemy_y[e] + kSizeH;
}

void PlatformEnv::Decollide(int p) {
  const double pre_x = kPlatformX[p] - kSizeW, pre_y = kPlatformY - kSizeH;
  const double post_x = kPlatformX[p] + kPlatformW[p], post_y = kPlatformY + kPlatformH;
  const double x = s_.player_x, y = s_.player_y;
  double nx = x, ny = y;
  if (x < kPlatformX[p]) {
    nx = pre_x;
  } else if (x > post_x - kSizeW) {
    nx = post_x;
  }
  if (y < kPlatformY) {
    ny = pre_y;
  } else if (y > post_y - kSizeH) {
    ny = post_y;
  }
  if (nx == x) {
    s_.player_vy = 0.0;
    s_.player_y = ny;
  } else if (ny == y) {
    s_.player_vx = 0.0;
    s_.player_x = nx;
  } else if (std::fabs(x - nx) < std::fabs(y - ny)) {
    s_.player_vx = 0.0;
    s_.player_x = nx;
  } else {
    s_.player_vy = 0.0;
    s_.player_y = ny;
  }
}

bool PlatformEnv::Substep(int action, double param, double* reward) {
  if (OnAnyPlatform()) {
    switch (action) {
      case kRun: Accelerate(param / kDt, 0.0); break;
      case kHop: JumpTo(param, 35.0); break;
      default: JumpTo(param, 25.0); break;
    }
  } else {
    Accelerate(0.0, -kGravity);
  }
  if (OnAnyPlatform()) s_.player_vx = Clip(s_.player_vx, 0.0, kMaxDxOn);
  const int enemy = s_.player_x > kPlatformX[1] ? 1 : 0;
  s_.player_x = s_.player_x + s_.player_vx * kDt;
  s_.player_y = s_.player_y + s_.player_vy * kDt;
  s_.player_x = Clip(s_.player_x, 0.0, kRightBound);
  s_.player_vx = s_.player_vx * kVelocityDecay;
  UpdateEnemy(enemy);
  for (int p = 0; p < 3; ++p) {
    if (CollidingPlatform(p)) {
      Decollide(p);
      s_.player_vx = 0.0;  // QUIRK: zeroed on every platform contact
    }
  }
  *reward = (s_.player_x - s_.xpos) / kRightBound;
  bool terminal = s_.player_y < kPlatformY + kPlatformH;
  if (CollidingEnemy(0) || CollidingEnemy(1)) terminal = true;
  if (s_.player_x >= kRightBound) {
    *reward = (kRightBound - s_.xpos) / kRightBound;
    terminal = true;
  }
  return terminal;
}

PlatformStepResult PlatformEnv::Step(int action, double param) {
  const double p = Clip(param, 0.0, kParamMax[action]);
  s_.xpos = s_.player_x;
  PlatformStepResult out;
  double t_left = 1.0;
  bool keep_going = true;
  while (keep_going) {
    out.terminal = Substep(action, p, &out.reward);
    if (action == kRun) {
      t_left -= kDt;
      keep_going = t_left > 0.0;
    } else {
      keep_going = !OnAnyPlatform();
    }
    if (out.terminal) keep_going = false;
    ++out.substeps;
  }
  return out;
}

void PlatformEnv::Observe(double* s) const {
  const int e = s_.player_x > kPlatformX[1] ? 1 : 0;
  double wd1, wd2, gap, pos;
  if (s_.player_x < kPlatformX[1]) {
    wd1 = 250.0, wd2 = 275.0, gap = 225.0, pos = 0.0;
  } else if (s_.player_x < kPlatformX[2]) {
    wd1 = 275.0, wd2 = 50.0, gap = 235.0, pos = 475.0;
  } else {
    wd1 = 50.0, wd2 = 0.0, gap = 0.0, pos = 985.0;
  }
  s[0] = (s_.player_x + 20.0) / 1055.0;
  s[1] = (s_.player_vx + 0.0) / 100.0;
  s[2] = (s_.enemy_x[e] + 0.0) / 1035.0;
  s[3] = (s_.enemy_dx[e] + 30.0) / 60.0;
  s[4] = (wd1 + 0.0) / 275.0;
  s[5] = (wd2 + 0.0) / 275.0;
  s[6] = (gap + 0.0) / 235.0;
  s[7] = (pos + 0.0) / 1035.0;
  s[8] = (0.0 + 0.0) / 1.0;
}

}  // namespace mpdqn::domains::platform
