#include "common/wire/policy_wire.h"

#include <atomic>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn {

void ArchitectureToProto(const nets::NetworkConfig& n, v1::NetworkArchitecture* out) {
  out->set_algorithm(nets::AlgorithmName(n.algorithm));
  out->set_state_size(n.state_size);
  out->mutable_param_sizes()->Assign(n.param_sizes.begin(), n.param_sizes.end());
  out->mutable_q_hidden()->Assign(n.q_hidden.begin(), n.q_hidden.end());
  out->mutable_actor_hidden()->Assign(n.actor_hidden.begin(), n.actor_hidden.end());
  out->set_q_activation(nets::ActivationName(n.q_activation));
  out->set_actor_activation(nets::ActivationName(n.actor_activation));
}

absl::StatusOr<nets::NetworkConfig> ArchitectureFromProto(const v1::NetworkArchitecture& a) {
  nets::NetworkConfig c;
  MPDQN_ASSIGN_OR_RETURN(c.algorithm, nets::ParseAlgorithm(a.algorithm()));
  c.state_size = a.state_size();
  c.param_sizes.assign(a.param_sizes().begin(), a.param_sizes().end());
  c.q_hidden.assign(a.q_hidden().begin(), a.q_hidden().end());
  c.actor_hidden.assign(a.actor_hidden().begin(), a.actor_hidden().end());
  MPDQN_ASSIGN_OR_RETURN(c.q_activation, nets::ParseActivation(a.q_activation()));
  MPDQN_ASSIGN_OR_RETURN(c.actor_activation, nets::ParseActivation(a.actor_activation()));
  MPDQN_RETURN_IF_ERROR(c.Validate());
  return c;
}

namespace {
std::atomic<uint64_t> tensor_conversions{0};
}  // namespace

uint64_t TensorConversions() { return tensor_conversions.load(); }

void TensorsToProto(const std::vector<nets::NamedTensor>& tensors,
                    google::protobuf::RepeatedPtrField<v1::Tensor>* out) {
  tensor_conversions.fetch_add(1, std::memory_order_relaxed);
  out->Clear();
  for (const nets::NamedTensor& t : tensors) {
    v1::Tensor* p = out->Add();
    p->set_name(t.name);
    p->mutable_shape()->Assign(t.shape.begin(), t.shape.end());
    p->mutable_data()->Assign(t.data.begin(), t.data.end());
  }
}

absl::StatusOr<std::vector<nets::NamedTensor>> TensorsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Tensor>& tensors) {
  if (tensors.size() > kMaxWireTensors) {
    return absl::InvalidArgumentError(
        absl::StrCat(tensors.size(), " tensors; at most ", kMaxWireTensors));
  }
  std::vector<nets::NamedTensor> out;
  out.reserve(tensors.size());
  for (const v1::Tensor& t : tensors) {
    int64_t elements = 1;
    for (int64_t d : t.shape()) {
      if (d < 0 || d > kMaxWireTensorElements || elements * d > kMaxWireTensorElements) {
        return absl::InvalidArgumentError(
            absl::StrCat("tensor '", t.name(), "': dimension ", d, " out of range"));
      }
      elements *= d;
    }
    if (elements != t.data_size()) {
      return absl::InvalidArgumentError(absl::StrCat("tensor '", t.name(), "': shape holds ",
                                                     elements, " values, data has ",
                                                     t.data_size()));
    }
    for (int i = 0; i < t.data_size(); ++i) {
      if (!std::isfinite(t.data(i))) {
        return absl::InvalidArgumentError(
            absl::StrCat("tensor '", t.name(), "': value ", i, " is not finite"));
      }
    }
    out.push_back({t.name(), {t.shape().begin(), t.shape().end()},
                   {t.data().begin(), t.data().end()}});
  }
  return out;
}

}  // namespace mpdqn
