#include "common/nets/q_network.h"

#include <numeric>

#include "common/status.h"

namespace mpdqn::nets {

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

dense::QNet DenseQNet(const QNetworkConfig& c, std::vector<dense::Mlp> nets) {
  dense::QNet q;
  q.head = c.head;
  q.state_size = c.state_size;
  q.param_sizes = c.param_sizes;
  q.nets = std::move(nets);
  return q;
}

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
  dense::QNet Dense() override { return DenseQNet(config_, {mlp_->Dense()}); }

 private:
  Mlp mlp_;
};

class MultiPassQNetwork final : public QNetwork {
 public:
  explicit MultiPassQNetwork(const QNetworkConfig& c) : QNetwork(c), mlp_(JointMlp(c)) {
    register_module("mlp", mlp_);
    // pass_mask[k, 0, j] = 1 if parameter j belongs to action k (block k keeps only x_k).
    const std::vector<int64_t> o = c.offsets();
    torch::Tensor mask = torch::zeros({c.num_actions(), 1, c.param_size()});
    for (int64_t a = 0; a < c.num_actions(); ++a) mask[a].slice(1, o[a], o[a + 1]).fill_(1.0f);
    mask_ = register_buffer("pass_mask", mask);
  }
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& params) override {
    const int64_t b = state.size(0), k = config_.num_actions();
    // K·B rows, block k = [s, x ⊙ m_k], through the MLP in one pass (few ops: LibTorch's
    // per-op overhead dominates at these sizes).
    const torch::Tensor x = (params.unsqueeze(0) * mask_).reshape({k * b, -1});
    const torch::Tensor all = mlp_->forward(torch::cat({state.repeat({k, 1}), x}, 1));
    // Q[:, a] = all[aB + i, a]: the diagonal of the [K, B, K] view.
    return all.view({k, b, k}).diagonal(0, 0, 2);
  }
  dense::QNet Dense() override { return DenseQNet(config_, {mlp_->Dense()}); }

 private:
  Mlp mlp_;
  torch::Tensor mask_;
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
  dense::QNet Dense() override {
    std::vector<dense::Mlp> nets;
    for (size_t a = 0; a < nets_->size(); ++a) nets.push_back(nets_[a]->as<Mlp>()->Dense());
    return DenseQNet(config_, std::move(nets));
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
