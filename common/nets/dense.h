// Dense kernels: the forward and backward passes of the P-DQN family's networks (MLPs, the
// parameter actor, the three Q heads) written directly over float buffers and BLAS sgemm, with
// no LibTorch dispatch and no autograd. At the paper's sizes LibTorch's per-op overhead costs
// more than the arithmetic (docs/performance.md); these kernels do the same maths in a handful
// of matrix products. The torch modules (mlp.h, q_network.h) stay the owners of the weights and
// hand out views of them (Dense()); the autograd path remains the reference for CUDA and tests.
//
// Layout: row-major throughout. A layer's weight is [out, in] (torch's nn::Linear layout, so a
// view points straight into the module's storage), activations are [rows, features].
//
// Multi-pass head (MP-DQN), exactly the K·B-row pass of q_network.h with the arithmetic that
// the zeroed blocks make redundant left out:
//   first layer   z_k = s·W_sᵀ + x_k·W_{x_k}ᵀ + b     (the zeroed x_j, j ≠ k, contribute 0)
//   output layer  Q_k = h_k·W_out[k]ᵀ + b_out[k]        (only the diagonal is ever used)
// so ∂Q_k/∂x_j = 0 for j ≠ k holds by construction, and the multi-pass overhead over a
// single-pass head is K·B rows in the hidden layers only.
#pragma once

#include <cstdint>
#include <vector>

namespace mpdqn::nets {

enum class Activation { kReLU, kLeakyReLU };  // leaky slope 0.01
enum class QHead { kSinglePass, kMultiPass, kSplit };

namespace dense {

// y = x·Wᵀ + b. `dw` / `db` accumulate gradients (null: the layer is not trained).
struct Layer {
  const float* w = nullptr;
  const float* b = nullptr;
  float* dw = nullptr;
  float* db = nullptr;
  int64_t in = 0, out = 0;
};

// layers[0..L−2] are followed by the activation, the last one too if activate_last.
struct Mlp {
  std::vector<Layer> layers;
  Activation activation = Activation::kReLU;
  bool activate_last = false;
  int64_t in() const { return layers.front().in; }
  int64_t out() const { return layers.back().out; }
};

// x(s) = mlp(s) + passthrough(s); the passthrough is never trained.
struct ParamActor {
  Mlp mlp;
  Layer passthrough;
};

// Q(s, x) → [B, K]. Single-pass and multi-pass: nets[0] on [s, x] (S + P inputs, K outputs);
// split: nets[k] on [s, x_k] with one output.
struct QNet {
  QHead head = QHead::kMultiPass;
  int64_t state_size = 0;
  std::vector<int64_t> param_sizes;
  std::vector<Mlp> nets;
  int64_t num_actions() const { return static_cast<int64_t>(param_sizes.size()); }
  int64_t param_size() const;
};

// Activations a forward pass keeps for its backward pass; reused across calls (buffers grow to
// the largest batch seen, nothing is allocated once they fit).
struct MlpTape {
  std::vector<std::vector<float>> out;  // post-activation output of each layer
  std::vector<float> grad, grad_next;   // backward scratch
};

struct QTape {
  std::vector<MlpTape> nets;
  std::vector<std::vector<float>> inputs;  // [s, x] / [s, x_k] rows per net (single-pass, split)
  std::vector<float> dinput, dq;           // backward scratch
  // Multi-pass scratch: s·W_sᵀ + b, W0's parameter columns transposed and their gradient,
  // Σ_k of the first layer's gradient.
  std::vector<float> state_pre, wx_t, dwx_t, state_grad;
};

// PA-DDPG's actor: h = trunk(s), α = h·W_αᵀ + b_α, x = h·W_xᵀ + b_x + passthrough(s); the
// passthrough is never trained.
struct DdpgActor {
  Mlp trunk;  // its hidden layers (at least one, NetworkConfig::Validate), all activated
  Layer alpha, x, passthrough;
};

struct DdpgActorTape {
  MlpTape trunk;
  std::vector<float> dh, scratch;
};

// Forward over n rows of x [n, in]; the result is tape->out.back() ([n, out]).
const float* Forward(const Mlp& mlp, const float* x, int64_t n, MlpTape* tape);
// Backward of the last Forward on the same x: dy [n, out] is the gradient of the output. Adds
// the parameter gradients into the layers' dw / db when param_grads (and they are non-null),
// and writes dx [n, in] when dx is non-null.
void Backward(const Mlp& mlp, const float* x, int64_t n, const float* dy, MlpTape* tape,
              float* dx, bool param_grads);

// x [B, P] for states s [B, S].
void ActorForward(const ParamActor& actor, const float* s, int64_t b, MlpTape* tape, float* x);
// Adds the actor's parameter gradients for the output gradient dx [B, P].
void ActorBackward(const ParamActor& actor, const float* s, int64_t b, const float* dx,
                   MlpTape* tape);

// q [B, K] for states s [B, S] and all parameters x [B, P].
void QForward(const QNet& q, const float* s, const float* x, int64_t b, QTape* tape, float* out);
// Backward of the last QForward on the same (s, x) for dq [B, K]: parameter gradients added
// when param_grads, dx [B, P] written when non-null.
void QBackward(const QNet& q, const float* s, const float* x, int64_t b, const float* dq,
               QTape* tape, float* dx, bool param_grads);

// α [B, K] and x [B, P] for states s [B, S].
void DdpgActorForward(const DdpgActor& actor, const float* s, int64_t b, DdpgActorTape* tape,
                      float* alpha, float* x);
// Backward of the last DdpgActorForward on the same s: adds the parameter gradients of both
// heads and the trunk for the output gradients dα [B, K] and dx [B, P].
void DdpgActorBackward(const DdpgActor& actor, const float* s, int64_t b, const float* dalpha,
                       const float* dx, DdpgActorTape* tape);

}  // namespace dense
}  // namespace mpdqn::nets
