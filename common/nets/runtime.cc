#include "common/nets/runtime.h"

#include <dlfcn.h>
#include <malloc.h>
#include <torch/cuda.h>
#include <torch/utils.h>

namespace mpdqn::nets {

void ConfigureTorchRuntime(int threads) {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  torch::set_num_threads(threads);
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set(threads);
  }
}

absl::StatusOr<torch::Device> ParseDevice(const std::string& name) {
  const bool cuda = torch::cuda::is_available();
  if (name == "cpu") return torch::Device(torch::kCPU);
  if (name == "cuda") {
    if (!cuda) {
      return absl::FailedPreconditionError(
          "--device=cuda, but this LibTorch build has no CUDA support or no GPU is visible");
    }
    return torch::Device(torch::kCUDA);
  }
  if (name == "auto") return cuda ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
  return absl::InvalidArgumentError("--device must be auto, cpu or cuda");
}

}  // namespace mpdqn::nets
