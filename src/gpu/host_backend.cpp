// The GPU backend's code on the host executor: the twin the CPU tests compare with the CPU solver.
#include "gpu/backend.hpp"
#include "gpu/host_executor.hpp"

namespace scribesph::gpu {

std::unique_ptr<DeviceSolver> make_host_backend(BackendInput input, GrainHooks* grain) {
  return std::make_unique<Backend<HostExecutor>>(std::move(input), grain);
}

}  // namespace scribesph::gpu
