#include "common/nets/runtime.h"

#include <dlfcn.h>
#include <malloc.h>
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

}  // namespace mpdqn::nets
