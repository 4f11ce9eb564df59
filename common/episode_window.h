// EpisodeWindow: the last N finished episodes' return, goal flag and length, and the figures
// every role reports over them (mean return, P(goal), mean length of goal episodes). One type
// for the learner's training and evaluation windows, the actor's and mpdqn-train's.
#pragma once

#include <cstddef>
#include <deque>

namespace mpdqn {

class EpisodeWindow {
 public:
  explicit EpisodeWindow(size_t capacity = 100) : capacity_(capacity) {}

  void Add(double episode_return, bool goal, int length = 0) {
    window_.push_back({episode_return, goal, length});
    if (window_.size() > capacity_) window_.pop_front();
  }
  bool empty() const { return window_.empty(); }
  size_t size() const { return window_.size(); }
  // 0 when empty.
  double mean_return() const {
    double sum = 0.0;
    for (const Entry& e : window_) sum += e.episode_return;
    return window_.empty() ? 0.0 : sum / static_cast<double>(window_.size());
  }
  double p_goal() const {
    double goals = 0.0;
    for (const Entry& e : window_) goals += e.goal ? 1.0 : 0.0;
    return window_.empty() ? 0.0 : goals / static_cast<double>(window_.size());
  }
  // Mean length of the goal episodes (0 if none).
  double steps_to_goal() const {
    double goals = 0.0, steps = 0.0;
    for (const Entry& e : window_) {
      if (e.goal) {
        goals += 1.0;
        steps += e.length;
      }
    }
    return goals > 0 ? steps / goals : 0.0;
  }

 private:
  struct Entry {
    double episode_return;
    bool goal;
    int length;
  };
  size_t capacity_;
  std::deque<Entry> window_;
};

}  // namespace mpdqn
