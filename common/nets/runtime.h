// Process-wide settings for torch work at the paper's (small) sizes: torch intra-op threads,
// the BLAS library's own threads (OpenBLAS, if that is the system BLAS), and a malloc that
// keeps freed tensor memory instead of returning it to the kernel (glibc otherwise mmaps and
// unmaps every tensor above 128 KiB, and the page faults cost more than the maths). Call
// once, first thing in main.
#pragma once

#include <string>

#include <torch/types.h>

#include "absl/status/statusor.h"

namespace mpdqn::nets {

void ConfigureTorchRuntime(int threads);

// "auto" (CUDA when this LibTorch has it and a GPU is visible, else CPU), "cpu" or "cuda"
// (FailedPrecondition without CUDA support).
absl::StatusOr<torch::Device> ParseDevice(const std::string& name);

}  // namespace mpdqn::nets
