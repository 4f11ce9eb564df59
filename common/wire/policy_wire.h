// Networks and weights ⇄ mpdqn.v1 (NetworkArchitecture, Tensor), for the learner's weight push
// and every client of it (actors, tools). The one place either direction is written. Reading is
// strict: an unknown algorithm or activation, a size outside NetworkConfig's bounds, or a tensor
// whose data does not fill its shape is an error, never a fallback.
#pragma once

#include <vector>

#include "absl/status/statusor.h"
#include "common/nets/network_config.h"
#include "google/protobuf/repeated_ptr_field.h"
#include "mpdqn/v1/learner_service.pb.h"

namespace mpdqn {

void ArchitectureToProto(const nets::NetworkConfig& networks, v1::NetworkArchitecture* out);
// The acting networks' configuration (validated with NetworkConfig::Validate).
absl::StatusOr<nets::NetworkConfig> ArchitectureFromProto(const v1::NetworkArchitecture& a);

void TensorsToProto(const std::vector<nets::NamedTensor>& tensors,
                    google::protobuf::RepeatedPtrField<v1::Tensor>* out);
// How many times TensorsToProto ran in this process (the learner converts each policy version
// once, whatever the number of watchers; tests count it).
uint64_t TensorConversions();
// At most kMaxWireTensors tensors, each with non-negative dimensions whose product (at most
// kMaxWireTensorElements) equals its data size, every value finite. Names and shapes against a
// network are checked by nets::ImportParameters.
inline constexpr int kMaxWireTensors = 256;
inline constexpr int64_t kMaxWireTensorElements = int64_t{1} << 26;
absl::StatusOr<std::vector<nets::NamedTensor>> TensorsFromProto(
    const google::protobuf::RepeatedPtrField<v1::Tensor>& tensors);

}  // namespace mpdqn
