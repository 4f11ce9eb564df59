// The dense kernels (common/nets/dense.h) against LibTorch autograd on the same weights: every
// head (single-pass, multi-pass, split) and PA-DDPG's actor and critic, 0–2 hidden layers, both
// activations, the parameter-loss options and mixed targets. The autograd path is itself checked against the reference
// in agent_parity_test (which runs the dense path too, as the CPU default).
// Tolerances: float32 sums in a different order.
//   traced tensors of one update:   |a − b| ≤ 1e−5·max|b| over the tensor (+1e−7)
//   weights after 5 updates:        |a − b| ≤ 2e−6 + 1e−5·|b|   (the golden weight rule; Adam ε 1e−3, see MakeConfig)
//   off-block ∂Q_k/∂x_j:            exactly 0 (multi-pass, split)
#include <gtest/gtest.h>

#include <string>

#include "absl/strings/str_cat.h"
#include "common/nets/dense.h"
#include "common/nets/policy.h"
#include "learner/agents/agent.h"
#include "tests/learner/jacobian.h"

namespace mpdqn::learner {
namespace {

using nets::Activation;
using nets::Algorithm;

struct Case {
  Algorithm algorithm;
  std::vector<int64_t> hidden;
  Activation activation;
  int options;  // index into ApplyOptions
};

std::string Name(const Case& c) {
  std::string h = c.hidden.empty() ? "none" : "";
  for (int64_t v : c.hidden) absl::StrAppend(&h, h.empty() ? "" : "x", v);
  return absl::StrCat(nets::AlgorithmName(c.algorithm), "_h", h, "_",
                      c.activation == Activation::kReLU ? "relu" : "leaky", "_opt", c.options);
}

void PrintTo(const Case& c, std::ostream* os) { *os << Name(c); }

// 0: defaults; 1: weighted + indexed + zero-index gradients; 2: average, β = 0.5;
// 3: random weights (fixed by the trace), no inverting gradients, no clipping.
void ApplyOptions(int options, AgentConfig* c) {
  switch (options) {
    case 1:
      c->weighting = ParamLossWeighting::kWeighted;
      c->indexed = true;
      c->zero_index_gradients = true;
      break;
    case 2:
      c->weighting = ParamLossWeighting::kAverage;
      c->beta = 0.5;
      break;
    case 3:
      c->weighting = ParamLossWeighting::kRandomWeighted;
      c->inverting_gradients = false;
      c->clip_grad = 0.0;
      break;
    default:
      break;
  }
}

AgentConfig MakeConfig(const Case& tc) {
  AgentConfig c;
  nets::NetworkConfig& n = c.networks;
  n.algorithm = tc.algorithm;
  n.state_size = 7;
  n.param_sizes = {2, 1, 0, 2};  // includes an action without parameters
  n.q_hidden = tc.hidden;
  n.actor_hidden = tc.hidden.empty() ? std::vector<int64_t>{} : std::vector<int64_t>{24};
  n.q_activation = n.actor_activation = tc.activation;
  n.actor_output_std = 0.1;  // large enough that the actor's parameters matter
  for (int64_t i = 0; i < n.param_size() * n.state_size; ++i) {
    n.passthrough_weight.push_back(0.05f * static_cast<float>((i % 5) - 2));
  }
  n.passthrough_bias.assign(static_cast<size_t>(n.param_size()), 0.1f);
  c.batch_size = 16;
  c.lr_q = 1e-2;
  c.lr_actor = 1e-2;
  c.clip_grad = 1.0;  // small, so that clipping is exercised
  // Adam's step lr·m̂/(√v̂ + ε) is ±lr for any gradient well above ε, whatever its size: with
  // the default ε = 1e−8 a gradient that is 1e−9 in one path and −1e−9 in the other (float
  // sums in another order, of terms that nearly cancel) moves a weight by 2·lr·0.09 between
  // them. A larger ε makes the step continuous in the gradient, so weights after several
  // updates are a fair comparison of the two paths.
  c.adam_eps = 1e-3;
  ApplyOptions(tc.options, &c);
  if (tc.algorithm == Algorithm::kPaddpg) c.weighting = ParamLossWeighting::kNone;  // P-DQN only
  return c;
}

Batch RandomBatch(const AgentConfig& c, int64_t b) {
  Batch batch;
  const int64_t s = c.networks.state_size;
  batch.states = torch::randn({b, s});
  batch.next_states = torch::randn({b, s});
  batch.actions = torch::randint(0, c.networks.num_actions(), {b}, torch::kInt64);
  batch.params = torch::rand({b, c.networks.param_size()}) * 2 - 1;
  batch.rewards = torch::randn({b});
  batch.terminals = (torch::rand({b}) < 0.25).to(torch::kFloat32);
  batch.returns = torch::randn({b});
  if (c.networks.algorithm == Algorithm::kPaddpg) {  // the actor's α stored with the step
    batch.scores = torch::rand({b, c.networks.num_actions()}) * 2 - 1;
  }
  return batch;
}

void ExpectWeightsClose(const std::string& what, torch::nn::Module& got, torch::nn::Module& want) {
  auto g = got.parameters(), w = want.parameters();
  ASSERT_EQ(g.size(), w.size());
  for (size_t i = 0; i < g.size(); ++i) {
    const torch::Tensor allowed = 2e-6 + 1e-5 * w[i].detach().abs();
    const double ratio = ((g[i].detach() - w[i].detach()).abs() / allowed).max().item<double>();
    EXPECT_LE(ratio, 1.0) << what << " parameter " << i;
  }
}

class DenseAgent : public ::testing::TestWithParam<Case> {};

TEST_P(DenseAgent, UpdatesMatchAutograd) {
  torch::manual_seed(11);
  AgentConfig dense_config = MakeConfig(GetParam());
  AgentConfig autograd_config = dense_config;
  autograd_config.dense_kernels = false;
  auto dense = MakeAgent(dense_config, torch::kCPU, 5);
  auto autograd = MakeAgent(autograd_config, torch::kCPU, 5);
  nets::HardUpdate(*autograd->online(), *dense->online());
  autograd->SyncTargets();
  dense->SyncTargets();
  for (int u = 0; u < 5; ++u) {
    const Batch batch = RandomBatch(dense_config, dense_config.batch_size);
    UpdateTrace dt, at;
    dt.random_weights = at.random_weights = {0.3, 0.9, 0.1, 0.5};
    const UpdateStats ds = dense->Update(batch, &dt);
    const UpdateStats as = autograd->Update(batch, &at);
    EXPECT_NEAR(ds.q_loss, as.q_loss, 1e-5 * std::abs(as.q_loss) + 1e-7) << "update " << u;
    EXPECT_NEAR(ds.actor_objective, as.actor_objective,
                1e-5 * std::abs(as.actor_objective) + 1e-7) << "update " << u;
    ASSERT_EQ(dt.values.size(), at.values.size()) << "update " << u;
    for (const auto& [key, want] : at.values) {
      ASSERT_TRUE(dt.values.count(key)) << key;
      const torch::Tensor got = dt.values[key].reshape(want.sizes()).to(torch::kFloat32);
      const torch::Tensor w = want.to(torch::kFloat32);
      const double scale = w.numel() ? w.abs().max().item<double>() : 0.0;
      const double error = w.numel() ? (got - w).abs().max().item<double>() : 0.0;
      EXPECT_LE(error, 1e-5 * scale + 1e-7) << "update " << u << " " << key;
    }
  }
  ExpectWeightsClose("online", *dense->online(), *autograd->online());
  ExpectWeightsClose("target", *dense->target(), *autograd->target());
}

std::vector<Case> Cases() {
  std::vector<Case> out;
  for (Algorithm a : {Algorithm::kPdqn, Algorithm::kMpdqn, Algorithm::kSpdqn, Algorithm::kPaddpg}) {
    for (const std::vector<int64_t>& h : {std::vector<int64_t>{}, {32}, {32, 16}}) {
      for (Activation act : {Activation::kReLU, Activation::kLeakyReLU}) {
        for (int o = 0; o < 4; ++o) {
          // PA-DDPG has no parameter-loss weighting (option 1 would repeat option 0), and its
          // actor needs a hidden layer.
          if (a == Algorithm::kPaddpg && (o == 1 || h.empty())) continue;
          out.push_back({a, h, act, o});
        }
      }
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllHeads, DenseAgent, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return Name(info.param); });

// ∂Q_k/∂x through the dense backward, one action at a time, against autograd's Jacobian; the
// off-block entries of the multi-pass and split heads are exactly zero.
TEST(DenseKernels, InputGradientsMatchAutogradAndOffBlockIsExactlyZero) {
  torch::manual_seed(12);
  for (nets::QHead head : {nets::QHead::kSinglePass, nets::QHead::kMultiPass, nets::QHead::kSplit}) {
    for (const std::vector<int64_t>& hidden : {std::vector<int64_t>{}, {16}, {16, 8}}) {
      nets::QNetworkConfig c{head, 5, {2, 1, 0, 3}, hidden, Activation::kLeakyReLU, 0.3};
      auto q = nets::MakeQNetwork(c);
      const int64_t b = 6, k_count = c.num_actions(), p = c.param_size();
      const torch::Tensor s = torch::randn({b, 5});
      const torch::Tensor x = torch::rand({b, p}) * 2 - 1;
      const torch::Tensor jac = testing::Jacobian(*q, s, x);  // [B, K, P]
      const nets::dense::QNet view = q->Dense();
      nets::dense::QTape tape;
      std::vector<float> values(b * k_count), dq(b * k_count), dx(b * p);
      const std::vector<int64_t> o = c.offsets();
      const std::string what = absl::StrCat(nets::QHeadName(head), " hidden ", hidden.size());
      double off_block = 0.0;
      for (int64_t k = 0; k < k_count; ++k) {
        nets::dense::QForward(view, s.data_ptr<float>(), x.data_ptr<float>(), b, &tape, values.data());
        std::fill(dq.begin(), dq.end(), 0.0f);
        for (int64_t i = 0; i < b; ++i) dq[i * k_count + k] = 1.0f;
        nets::dense::QBackward(view, s.data_ptr<float>(), x.data_ptr<float>(), b, dq.data(), &tape,
                               dx.data(), false);
        const torch::Tensor got = torch::from_blob(dx.data(), {b, p}).clone();
        const torch::Tensor want = jac.select(1, k);
        const double scale = jac.abs().max().item<double>();
        EXPECT_LE((got - want).abs().max().item<double>(), 1e-5 * scale) << what << " action " << k;
        for (int64_t j = 0; j < p; ++j) {
          if (j < o[k] || j >= o[k + 1]) {
            off_block = std::max(off_block, got.select(1, j).abs().max().item<double>());
          }
        }
      }
      const torch::Tensor want_q = q->forward(s, x);
      const torch::Tensor got_q = torch::from_blob(values.data(), {b, k_count}).clone();
      EXPECT_LE((got_q - want_q).abs().max().item<double>(), 1e-5 * want_q.abs().max().item<double>())
          << what;
      if (head == nets::QHead::kSinglePass) {
        EXPECT_GT(off_block, 0.0) << what << ": P-DQN couples all parameters";
      } else {
        EXPECT_EQ(off_block, 0.0) << what;
      }
    }
  }
}

// Acting on the CPU takes the dense path; it must agree with the modules' forward.
TEST(DenseKernels, GreedyActMatchesTheModulesForward) {
  torch::manual_seed(13);
  for (Algorithm a : {Algorithm::kPdqn, Algorithm::kMpdqn, Algorithm::kSpdqn}) {
    AgentConfig c = MakeConfig({a, {32, 16}, Activation::kReLU, 0});
    nets::PolicyNetworks policy(c.networks);
    const torch::Tensor s = torch::randn({64, c.networks.state_size});
    const nets::GreedyActions g = policy->Act(s);
    torch::NoGradGuard no_grad;
    const torch::Tensor x = policy->param_actor()->forward(s);
    const torch::Tensor q = policy->q().forward(s, x);
    EXPECT_LE((g.params - x).abs().max().item<double>(), 1e-5 * x.abs().max().item<double>());
    EXPECT_LE((g.values - q).abs().max().item<double>(), 1e-5 * q.abs().max().item<double>());
    const torch::Tensor top2 = std::get<0>(q.topk(2, 1));
    const torch::Tensor margin = top2.select(1, 0) - top2.select(1, 1);
    const torch::Tensor want = q.argmax(1);
    for (int64_t i = 0; i < s.size(0); ++i) {
      if (margin[i].item<double>() > 1e-5) {
        EXPECT_EQ(g.actions[i].item<int64_t>(), want[i].item<int64_t>()) << i;
      }
    }
  }
}

}  // namespace
}  // namespace mpdqn::learner
