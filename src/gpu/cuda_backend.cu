// The GPU backend on a CUDA device: gpu/backend.hpp over gpu/cuda_executor.cuh.
#include "core/error.hpp"
#include "gpu/backend.hpp"
#include "gpu/cuda_executor.cuh"

namespace scribesph::gpu {

bool cuda_backend_built() { return true; }

std::string cuda_device_problem() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) return std::string("no usable CUDA device: ") + cudaGetErrorName(e) + " (" + cudaGetErrorString(e) + ")";
  if (count == 0) return "no CUDA device found (cudaGetDeviceCount: 0)";
  return {};
}

CudaDeviceInfo cuda_device_info() {
  CudaDeviceInfo info;
  if (!cuda_device_problem().empty()) return info;
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, 0) != cudaSuccess) return info;
  info.name = prop.name;
  info.memory_bytes = prop.totalGlobalMem;
  return info;
}

std::unique_ptr<DeviceSolver> make_cuda_backend(BackendInput input, GrainHooks* grain) {
  const std::string problem = cuda_device_problem();
  if (!problem.empty()) throw InputError("--device gpu: " + problem);
  return std::make_unique<Backend<CudaExecutor>>(std::move(input), grain);
}

}  // namespace scribesph::gpu
