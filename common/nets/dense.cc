#include "common/nets/dense.h"

#include <cblas.h>

#include <algorithm>
#include <cstring>
#include <numeric>


namespace mpdqn::nets::dense {
namespace {

constexpr float kLeakySlope = 0.01f;

// The element-wise loops are compiled twice, for AVX2 and for the baseline x86-64, and the
// loader picks one for the CPU at hand. Only the vector width differs: each element sees the
// same IEEE operations in the same order (no FMA: -ffp-contract=off), so results are
// identical on every machine.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MPDQN_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MPDQN_VECTOR_CLONES
#endif

int I(int64_t v) { return static_cast<int>(v); }

// C[m, n] = A[m, k]·B[n, k]ᵀ + beta·C   (a linear layer's forward: rows · Wᵀ)
void GemmNT(int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b,
            int64_t ldb, float beta, float* c, int64_t ldc) {
  if (m == 0 || n == 0 || k == 0) return;
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, I(m), I(n), I(k), 1.0f, a, I(lda), b,
              I(ldb), beta, c, I(ldc));
}

// C[m, n] += A[k, m]ᵀ·B[k, n]   (a weight gradient: dYᵀ · X)
void GemmTNAccumulate(int64_t m, int64_t n, int64_t k, const float* a, int64_t lda,
                      const float* b, int64_t ldb, float* c, int64_t ldc) {
  if (m == 0 || n == 0 || k == 0) return;
  cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, I(m), I(n), I(k), 1.0f, a, I(lda), b,
              I(ldb), 1.0f, c, I(ldc));
}

// C[m, n] = A[m, k]·B[k, n]   (an input gradient: dY · W)
void GemmNN(int64_t m, int64_t n, int64_t k, const float* a, int64_t lda, const float* b,
            int64_t ldb, float* c, int64_t ldc) {
  if (m == 0 || n == 0) return;
  if (k == 0) {
    for (int64_t i = 0; i < m; ++i) std::fill(c + i * ldc, c + i * ldc + n, 0.0f);
    return;
  }
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, I(m), I(n), I(k), 1.0f, a, I(lda), b,
              I(ldb), 0.0f, c, I(ldc));
}

void FillRowsWithBias(const float* bias, int64_t rows, int64_t cols, float* y) {
  for (int64_t i = 0; i < rows; ++i) std::memcpy(y + i * cols, bias, cols * sizeof(float));
}

// y [n, out] = x [n, in] (row stride ldx) · Wᵀ + b.
void LinearForward(const Layer& l, const float* x, int64_t ldx, int64_t n, float* y) {
  FillRowsWithBias(l.b, n, l.out, y);
  GemmNT(n, l.out, l.in, x, ldx, l.w, l.in, 1.0f, y, l.out);
}

MPDQN_VECTOR_CLONES void ActivateInPlace(Activation a, float* y, int64_t count) {
  if (a == Activation::kReLU) {
    for (int64_t i = 0; i < count; ++i) y[i] = y[i] > 0.0f ? y[i] : 0.0f;
  } else {
    for (int64_t i = 0; i < count; ++i) y[i] *= y[i] > 0.0f ? 1.0f : kLeakySlope;
  }
}

// g ← g ⊙ act'(z), from the activation's output y (y > 0 ⇔ z > 0 for both activations).
// Loops here multiply by a selected factor rather than select between products: with the
// default -ftrapping-math the compiler will not speculate a product, so that form would not
// vectorise (and mispredicts on random signs).
MPDQN_VECTOR_CLONES void ActivationBackward(Activation a, const float* y, float* g, int64_t count) {
  if (a == Activation::kReLU) {
    for (int64_t i = 0; i < count; ++i) g[i] = y[i] > 0.0f ? g[i] : 0.0f;
  } else {
    for (int64_t i = 0; i < count; ++i) g[i] *= y[i] > 0.0f ? 1.0f : kLeakySlope;
  }
}

// db += Σ_rows g.
MPDQN_VECTOR_CLONES void AddColumnSums(const float* g, int64_t rows, int64_t cols, float* db) {
  for (int64_t i = 0; i < rows; ++i) {
    const float* row = g + i * cols;
    for (int64_t j = 0; j < cols; ++j) db[j] += row[j];
  }
}

bool Activated(const Mlp& m, size_t l) { return l + 1 < m.layers.size() || m.activate_last; }

void Resize(std::vector<float>& v, int64_t n) { v.resize(static_cast<size_t>(n)); }

// Backward through layers [first, last] of `m` (inclusive, last ≥ first). On entry t->grad
// holds the gradient of layer `last`'s (activated) output, rows × m.layers[last].out, or of
// its pre-activation when last_activation_done. On return it holds the gradient of layer
// `first`'s pre-activation; the parameter gradients of layers first+1..last are added, and the
// gradient reaching layer first's input is not computed.
void BackwardLayers(const Mlp& m, size_t first, size_t last, int64_t rows, MlpTape* t,
                    bool param_grads, bool last_activation_done = false) {
  for (size_t l = last + 1; l-- > first;) {
    const Layer& layer = m.layers[l];
    const bool done = last_activation_done && l == last;
    if (Activated(m, l) && !done) {
      ActivationBackward(m.activation, t->out[l].data(), t->grad.data(), rows * layer.out);
    }
    if (l == first) break;
    const float* input = t->out[l - 1].data();
    if (param_grads && layer.dw) {
      GemmTNAccumulate(layer.out, layer.in, rows, t->grad.data(), layer.out, input, layer.in,
                       layer.dw, layer.in);
      AddColumnSums(t->grad.data(), rows, layer.out, layer.db);
    }
    Resize(t->grad_next, rows * layer.in);
    GemmNN(rows, layer.in, layer.out, t->grad.data(), layer.out, layer.w, layer.in,
           t->grad_next.data(), layer.in);
    t->grad.swap(t->grad_next);
  }
}

// Forward through layers [first, end) on `rows` rows of `input` (layer first's input).
void ForwardLayers(const Mlp& m, size_t first, size_t end, const float* input, int64_t rows,
                   MlpTape* t) {
  for (size_t l = first; l < end; ++l) {
    const Layer& layer = m.layers[l];
    Resize(t->out[l], rows * layer.out);
    LinearForward(layer, input, layer.in, rows, t->out[l].data());
    if (Activated(m, l)) ActivateInPlace(m.activation, t->out[l].data(), rows * layer.out);
    input = t->out[l].data();
  }
}

std::vector<int64_t> Offsets(const std::vector<int64_t>& sizes) {
  std::vector<int64_t> o = {0};
  for (int64_t p : sizes) o.push_back(o.back() + p);
  return o;
}

// Rows [s_i, x_i[from, from + width)] into `out` ([b, S + width]).
void ConcatRows(const float* s, int64_t ss, const float* x, int64_t ld_x, int64_t from,
                int64_t width, int64_t b, std::vector<float>* out) {
  const int64_t cols = ss + width;
  Resize(*out, b * cols);
  for (int64_t i = 0; i < b; ++i) {
    std::memcpy(out->data() + i * cols, s + i * ss, ss * sizeof(float));
    std::memcpy(out->data() + i * cols + ss, x + i * ld_x + from, width * sizeof(float));
  }
}

// ---- multi-pass head ----

// The parameter columns of W0 ([h, S + P]) transposed into wx_t [P, h], so that the loops
// over the h units below are contiguous.
void TransposeParamColumns(const Layer& l0, int64_t ss, int64_t p, std::vector<float>* wx_t) {
  const int64_t h = l0.out;
  Resize(*wx_t, p * h);
  for (int64_t u = 0; u < h; ++u) {
    for (int64_t j = 0; j < p; ++j) (*wx_t)[j * h + u] = l0.w[u * l0.in + ss + j];
  }
}

MPDQN_VECTOR_CLONES void MultiPassForward(const QNet& q, const float* s, const float* x, int64_t b, QTape* tape,
                      float* out) {
  const Mlp& m = q.nets[0];
  MlpTape& t = tape->nets[0];
  const size_t num_layers = m.layers.size();
  t.out.resize(num_layers);
  const int64_t k_count = q.num_actions(), ss = q.state_size, p = q.param_size();
  const std::vector<int64_t> o = Offsets(q.param_sizes);
  const Layer& l0 = m.layers[0];
  const int64_t h = l0.out, ld0 = l0.in;  // W0 is [h, S + P]
  // a = s·W_sᵀ + b once; z_k = a + x_k·W_{x_k}ᵀ for every block (P_k is a few columns: plain
  // loops), activated in the same pass unless layer 0 is the output layer.
  std::vector<float>& a = tape->state_pre;
  Resize(a, b * h);
  FillRowsWithBias(l0.b, b, h, a.data());
  GemmNT(b, h, ss, s, ss, l0.w, ld0, 1.0f, a.data(), h);
  TransposeParamColumns(l0, ss, p, &tape->wx_t);
  std::vector<float>& z = t.out[0];
  Resize(z, k_count * b * h);
  const bool activate = num_layers > 1;
  const bool relu = m.activation == Activation::kReLU;
  for (int64_t k = 0; k < k_count; ++k) {
    for (int64_t i = 0; i < b; ++i) {
      float* zi = z.data() + (k * b + i) * h;
      const float* ai = a.data() + i * h;
      std::memcpy(zi, ai, h * sizeof(float));
      for (int64_t j = o[k]; j < o[k + 1]; ++j) {
        const float xv = x[i * p + j];
        const float* wj = tape->wx_t.data() + j * h;
        for (int64_t u = 0; u < h; ++u) zi[u] += xv * wj[u];
      }
      if (activate) {
        if (relu) {
          for (int64_t u = 0; u < h; ++u) zi[u] = zi[u] > 0.0f ? zi[u] : 0.0f;
        } else {
          for (int64_t u = 0; u < h; ++u) zi[u] *= zi[u] > 0.0f ? 1.0f : kLeakySlope;
        }
      }
    }
  }
  if (!activate) {  // the first layer is the output layer: keep its diagonal
    for (int64_t k = 0; k < k_count; ++k) {
      for (int64_t i = 0; i < b; ++i) out[i * k_count + k] = z[(k * b + i) * h + k];
    }
    return;
  }
  // Hidden layers 1..L−2 on all K·B rows.
  ForwardLayers(m, 1, num_layers - 1, z.data(), k_count * b, &t);
  const float* input = t.out[num_layers - 2].data();
  // Output layer: row block k only needs output k.
  const Layer& lo = m.layers[num_layers - 1];
  for (int64_t k = 0; k < k_count; ++k) {
    cblas_sgemv(CblasRowMajor, CblasNoTrans, I(b), I(lo.in), 1.0f, input + k * b * lo.in, I(lo.in),
                lo.w + k * lo.in, 1, 0.0f, out + k, I(k_count));
    for (int64_t i = 0; i < b; ++i) out[i * k_count + k] += lo.b[k];
  }
}

MPDQN_VECTOR_CLONES void MultiPassBackward(const QNet& q, const float* s, const float* x, int64_t b, const float* dq,
                       QTape* tape, float* dx, bool param_grads) {
  const Mlp& m = q.nets[0];
  MlpTape& t = tape->nets[0];
  const size_t num_layers = m.layers.size();
  const int64_t k_count = q.num_actions(), ss = q.state_size, p = q.param_size();
  const std::vector<int64_t> o = Offsets(q.param_sizes);
  const Layer& l0 = m.layers[0];
  const int64_t h = l0.out, ld0 = l0.in;
  if (num_layers == 1) {
    Resize(t.grad, k_count * b * h);
    std::fill(t.grad.begin(), t.grad.end(), 0.0f);
    for (int64_t k = 0; k < k_count; ++k) {
      for (int64_t i = 0; i < b; ++i) t.grad[(k * b + i) * h + k] = dq[i * k_count + k];
    }
  } else {
    // Output layer: block k's rows get dq[:, k]·W_out[k]; the last hidden layer's activation
    // is applied in the same pass.
    const Layer& lo = m.layers[num_layers - 1];
    const float* h_last = t.out[num_layers - 2].data();
    const float slope = m.activation == Activation::kReLU ? 0.0f : kLeakySlope;
    Resize(t.grad, k_count * b * lo.in);
    for (int64_t k = 0; k < k_count; ++k) {
      const float* __restrict w = lo.w + k * lo.in;
      for (int64_t i = 0; i < b; ++i) {
        const float d = dq[i * k_count + k];
        const float* __restrict y = h_last + (k * b + i) * lo.in;
        float* __restrict g = t.grad.data() + (k * b + i) * lo.in;
        for (int64_t j = 0; j < lo.in; ++j) g[j] = d * w[j];
        for (int64_t j = 0; j < lo.in; ++j) g[j] *= y[j] > 0.0f ? 1.0f : slope;
      }
      if (param_grads && lo.dw) {
        cblas_sgemv(CblasRowMajor, CblasTrans, I(b), I(lo.in), 1.0f, h_last + k * b * lo.in,
                    I(lo.in), dq + k, I(k_count), 1.0f, lo.dw + k * lo.in, 1);
        float sum = 0.0f;
        for (int64_t i = 0; i < b; ++i) sum += dq[i * k_count + k];
        lo.db[k] += sum;
      }
    }
    // Through hidden layers L−2..1 (their activations) and layer 0's activation.
    if (num_layers > 2) BackwardLayers(m, 0, num_layers - 2, k_count * b, &t, param_grads, true);
  }
  const float* dz = t.grad.data();  // [K·B, h]: gradient of the first layer's pre-activation
  if (param_grads && l0.dw) {
    // W_s and b see every block's gradient: sum the blocks first (one pass), then one product.
    std::vector<float>& sg = tape->state_grad;
    Resize(sg, b * h);
    std::memcpy(sg.data(), dz, b * h * sizeof(float));
    for (int64_t k = 1; k < k_count; ++k) {
      const float* blk = dz + k * b * h;
      for (int64_t i = 0; i < b * h; ++i) sg[i] += blk[i];
    }
    GemmTNAccumulate(h, ss, b, sg.data(), h, s, ss, l0.dw, ld0);
    AddColumnSums(sg.data(), b, h, l0.db);
    // W_{x_k} sees block k only: accumulate transposed (contiguous over h), then add.
    std::vector<float>& dwx = tape->dwx_t;
    Resize(dwx, p * h);
    std::fill(dwx.begin(), dwx.end(), 0.0f);
    for (int64_t k = 0; k < k_count; ++k) {
      for (int64_t i = 0; i < b; ++i) {
        const float* gi = dz + (k * b + i) * h;
        for (int64_t j = o[k]; j < o[k + 1]; ++j) {
          const float xv = x[i * p + j];
          float* dj = dwx.data() + j * h;
          for (int64_t u = 0; u < h; ++u) dj[u] += xv * gi[u];
        }
      }
    }
    for (int64_t u = 0; u < h; ++u) {
      for (int64_t j = 0; j < p; ++j) l0.dw[u * ld0 + ss + j] += dwx[j * h + u];
    }
  }
  if (dx) {
    for (int64_t k = 0; k < k_count; ++k) {
      GemmNN(b, q.param_sizes[k], h, dz + k * b * h, h, l0.w + ss + o[k], ld0, dx + o[k], p);
    }
  }
}

}  // namespace

int64_t QNet::param_size() const {
  return std::accumulate(param_sizes.begin(), param_sizes.end(), int64_t{0});
}

const float* Forward(const Mlp& mlp, const float* x, int64_t n, MlpTape* tape) {
  tape->out.resize(mlp.layers.size());
  ForwardLayers(mlp, 0, mlp.layers.size(), x, n, tape);
  return tape->out.back().data();
}

void Backward(const Mlp& mlp, const float* x, int64_t n, const float* dy, MlpTape* tape,
              float* dx, bool param_grads) {
  const size_t last = mlp.layers.size() - 1;
  Resize(tape->grad, n * mlp.out());
  std::memcpy(tape->grad.data(), dy, n * mlp.out() * sizeof(float));
  BackwardLayers(mlp, 0, last, n, tape, param_grads);
  const Layer& l0 = mlp.layers[0];
  if (param_grads && l0.dw) {
    GemmTNAccumulate(l0.out, l0.in, n, tape->grad.data(), l0.out, x, l0.in, l0.dw, l0.in);
    AddColumnSums(tape->grad.data(), n, l0.out, l0.db);
  }
  if (dx) GemmNN(n, l0.in, l0.out, tape->grad.data(), l0.out, l0.w, l0.in, dx, l0.in);
}

void ActorForward(const ParamActor& actor, const float* s, int64_t b, MlpTape* tape, float* x) {
  const float* y = Forward(actor.mlp, s, b, tape);
  LinearForward(actor.passthrough, s, actor.passthrough.in, b, x);
  const int64_t n = b * actor.mlp.out();
  for (int64_t i = 0; i < n; ++i) x[i] = y[i] + x[i];
}

void ActorBackward(const ParamActor& actor, const float* s, int64_t b, const float* dx,
                   MlpTape* tape) {
  Backward(actor.mlp, s, b, dx, tape, nullptr, true);
}

void QForward(const QNet& q, const float* s, const float* x, int64_t b, QTape* tape, float* out) {
  const int64_t k_count = q.num_actions(), p = q.param_size();
  tape->nets.resize(q.nets.size());
  tape->inputs.resize(q.nets.size());
  switch (q.head) {
    case QHead::kMultiPass:
      MultiPassForward(q, s, x, b, tape, out);
      return;
    case QHead::kSinglePass: {
      ConcatRows(s, q.state_size, x, p, 0, p, b, &tape->inputs[0]);
      const float* y = Forward(q.nets[0], tape->inputs[0].data(), b, &tape->nets[0]);
      std::memcpy(out, y, b * k_count * sizeof(float));
      return;
    }
    case QHead::kSplit: {
      const std::vector<int64_t> o = Offsets(q.param_sizes);
      for (int64_t k = 0; k < k_count; ++k) {
        ConcatRows(s, q.state_size, x, p, o[k], q.param_sizes[k], b, &tape->inputs[k]);
        const float* y = Forward(q.nets[k], tape->inputs[k].data(), b, &tape->nets[k]);
        for (int64_t i = 0; i < b; ++i) out[i * k_count + k] = y[i];
      }
      return;
    }
  }
}

void QBackward(const QNet& q, const float* s, const float* x, int64_t b, const float* dq,
               QTape* tape, float* dx, bool param_grads) {
  const int64_t k_count = q.num_actions(), p = q.param_size(), ss = q.state_size;
  switch (q.head) {
    case QHead::kMultiPass:
      MultiPassBackward(q, s, x, b, dq, tape, dx, param_grads);
      return;
    case QHead::kSinglePass: {
      float* din = nullptr;
      if (dx) {
        Resize(tape->dinput, b * (ss + p));
        din = tape->dinput.data();
      }
      Backward(q.nets[0], tape->inputs[0].data(), b, dq, &tape->nets[0], din, param_grads);
      if (dx) {
        for (int64_t i = 0; i < b; ++i) std::memcpy(dx + i * p, din + i * (ss + p) + ss, p * sizeof(float));
      }
      return;
    }
    case QHead::kSplit: {
      const std::vector<int64_t> o = Offsets(q.param_sizes);
      Resize(tape->dq, b);
      for (int64_t k = 0; k < k_count; ++k) {
        const int64_t pk = q.param_sizes[k], cols = ss + pk;
        for (int64_t i = 0; i < b; ++i) tape->dq[i] = dq[i * k_count + k];
        float* din = nullptr;
        if (dx) {
          Resize(tape->dinput, b * cols);
          din = tape->dinput.data();
        }
        Backward(q.nets[k], tape->inputs[k].data(), b, tape->dq.data(), &tape->nets[k], din, param_grads);
        if (dx) {
          for (int64_t i = 0; i < b; ++i) std::memcpy(dx + i * p + o[k], din + i * cols + ss, pk * sizeof(float));
        }
      }
      return;
    }
  }
}

void DdpgActorForward(const DdpgActor& actor, const float* s, int64_t b, DdpgActorTape* tape,
                      float* alpha, float* x) {
  const float* h = Forward(actor.trunk, s, b, &tape->trunk);
  const int64_t hs = actor.trunk.out();
  LinearForward(actor.alpha, h, hs, b, alpha);
  LinearForward(actor.x, h, hs, b, x);
  Resize(tape->scratch, b * actor.x.out);
  LinearForward(actor.passthrough, s, actor.passthrough.in, b, tape->scratch.data());
  const int64_t n = b * actor.x.out;
  for (int64_t i = 0; i < n; ++i) x[i] = x[i] + tape->scratch[i];
}

void DdpgActorBackward(const DdpgActor& actor, const float* s, int64_t b, const float* dalpha,
                       const float* dx, DdpgActorTape* tape) {
  const float* h = tape->trunk.out.back().data();
  const int64_t hs = actor.trunk.out();
  for (const auto& [layer, dy] : {std::pair{&actor.alpha, dalpha}, std::pair{&actor.x, dx}}) {
    if (layer->dw) {
      GemmTNAccumulate(layer->out, layer->in, b, dy, layer->out, h, hs, layer->dw, layer->in);
      AddColumnSums(dy, b, layer->out, layer->db);
    }
  }
  // dh = dα·W_α + dx·W_x
  Resize(tape->dh, b * hs);
  Resize(tape->scratch, b * hs);
  GemmNN(b, hs, actor.alpha.out, dalpha, actor.alpha.out, actor.alpha.w, hs, tape->dh.data(), hs);
  GemmNN(b, hs, actor.x.out, dx, actor.x.out, actor.x.w, hs, tape->scratch.data(), hs);
  for (int64_t i = 0; i < b * hs; ++i) tape->dh[i] = tape->dh[i] + tape->scratch[i];
  Backward(actor.trunk, s, b, tape->dh.data(), &tape->trunk, nullptr, true);
}

}  // namespace mpdqn::nets::dense
