#include "common/nets/q_network.h"

#include <numeric>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::nets {

absl::StatusOr<QHead> ParseQHead(const std::string& name) {
  if (name == "single" || name == "pdqn") return QHead::kSinglePass;
  if (name == "multi" || name == "mpdqn") return QHead::kMultiPass;
  if (name == "split" || name == "spdqn") return QHead::kSplit;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown Q head '", name, "' (single, multi, split)"));
}

const char* QHeadName(QHead head) {
  switch (head) {
    case QHead::kSinglePass: return "single";
    case QHead::kMultiPass: return "multi";
    case QHead::kSplit: return "split";
  }
  return "?";
}

int64_t QNetworkConfig::param_size() const {
  return std::accumulate(param_sizes.begin(), param_sizes.end(), int64_t{0});
}

std::vector<int64_t> QNetworkConfig::offsets() const {
  std::vector<int64_t> o = {0};
  for (int64_t p : param_sizes) o.push_back(o.back() + p);
  return o;
}

namespace {

MlpConfig JointMlp(const QNetworkConfig& c) {
  return MlpConfig{c.state_size + c.param_size(), c.hidden, c.num_actions(), c.activation,
                   c.output_init_std};
}

class SinglePassQNetwork final : public QNetwork {
 public:
  explicit SinglePassQNetwork(const QNetworkConfig& c) : QNetwork(c), mlp_(JointMlp(c)) {
    register_module("mlp", mlp_);
  }
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& params) override {
    return mlp_->forward(torch::cat({state, params}, 1));
  }

 private:
  Mlp mlp_;
};

class MultiPassQNetwork final : public QNetwork {
 public:
  explicit MultiPassQNetwork(const QNetworkConfig& c)
      : QNetwork(c), mlp_(JointMlp(c)), offsets_(c.offsets()) {
    register_module("mlp", mlp_);
  }
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& params) override {
    const int64_t b = state.size(0), k = config_.num_actions(), s = config_.state_size;
    // [s, 0] repeated K times, then block k's parameters copied into rows kB..kB+B−1.
    torch::Tensor x = torch::cat({state, torch::zeros_like(params)}, 1).repeat({k, 1});
    for (int64_t a = 0; a < k; ++a) {
      x.slice(0, a * b, (a + 1) * b)
          .slice(1, s + offsets_[a], s + offsets_[a + 1])
          .copy_(params.slice(1, offsets_[a], offsets_[a + 1]));
    }
    const torch::Tensor all = mlp_->forward(x);  // [K·B, K]
    std::vector<torch::Tensor> diagonal;
    diagonal.reserve(k);
    for (int64_t a = 0; a < k; ++a) {
      diagonal.push_back(all.slice(0, a * b, (a + 1) * b).select(1, a).unsqueeze(1));
    }
    return torch::cat(diagonal, 1);
  }

 private:
  Mlp mlp_;
  std::vector<int64_t> offsets_;
};

class SplitQNetwork final : public QNetwork {
 public:
  explicit SplitQNetwork(const QNetworkConfig& c) : QNetwork(c), offsets_(c.offsets()) {
    nets_ = register_module("split_networks", torch::nn::ModuleList());
    for (int64_t a = 0; a < c.num_actions(); ++a) {
      nets_->push_back(Mlp(MlpConfig{c.state_size + c.param_sizes[a], c.hidden, 1, c.activation,
                                     c.output_init_std}));
    }
  }
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& params) override {
    std::vector<torch::Tensor> q;
    for (int64_t a = 0; a < config_.num_actions(); ++a) {
      torch::Tensor in = torch::cat({state, params.slice(1, offsets_[a], offsets_[a + 1])}, 1);
      q.push_back(nets_[a]->as<Mlp>()->forward(in));
    }
    return torch::cat(q, 1);
  }

 private:
  torch::nn::ModuleList nets_;
  std::vector<int64_t> offsets_;
};

}  // namespace

std::shared_ptr<QNetwork> MakeQNetwork(const QNetworkConfig& config) {
  MPDQN_CHECK(config.state_size > 0 && config.num_actions() > 0);
  switch (config.head) {
    case QHead::kSinglePass: return std::make_shared<SinglePassQNetwork>(config);
    case QHead::kMultiPass: return std::make_shared<MultiPassQNetwork>(config);
    case QHead::kSplit: return std::make_shared<SplitQNetwork>(config);
  }
  return nullptr;
}

}  // namespace mpdqn::nets
