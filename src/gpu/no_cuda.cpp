// A build without nvcc: the CUDA backend's entry points say so (gpu/cuda_backend.cu replaces this
// file when CMake finds CUDA).
#if !defined(SCRIBESPH_WITH_CUDA)
#include <stdexcept>

#include "core/error.hpp"
#include "gpu/device_solver.hpp"

namespace scribesph::gpu {

bool cuda_backend_built() { return false; }

std::string cuda_device_problem() {
  return "this build has no CUDA backend (configure with nvcc on PATH, or -DCMAKE_CUDA_COMPILER=..., and "
         "-DSCRIBESPH_CUDA=ON; docs/gpu.md)";
}

CudaDeviceInfo cuda_device_info() { return {}; }

std::unique_ptr<DeviceSolver> make_cuda_backend(BackendInput, GrainHooks*) {
  throw InputError("--device gpu: " + cuda_device_problem());
}

}  // namespace scribesph::gpu
#endif
