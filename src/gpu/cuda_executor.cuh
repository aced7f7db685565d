#pragma once
// The CUDA executor: gpu/backend.hpp's primitives on a CUDA device. Same contracts as
// gpu/host_executor.hpp; the reductions differ in order (a fixed-shape tree here, serial there),
// and are deterministic: the same n gives the same tree, so two runs give the same bits.
#include <cuda_runtime.h>
#include <cub/device/device_scan.cuh>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace scribesph::gpu {

inline void cuda_check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string("CUDA error in ") + what + ": " + cudaGetErrorString(e));
}

namespace cuda_detail {

constexpr int threads = 256;
constexpr int lane_items = 16;  // items per block of for_each_with_lanes (8 threads each)
constexpr int max_blocks = 1024;

template <class F>
__global__ void for_each_kernel(std::size_t n, F f) {
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}

template <int K, class Partial, class Finish>
__global__ void lanes_kernel(std::size_t n, Partial partial, Finish finish) {
  __shared__ double lanes[lane_items * 8 * K];
  const int local = threadIdx.x / 8, lane = threadIdx.x % 8;
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * lane_items + local;
  double* mine = lanes + (8 * local + lane) * K;
  if (i < n) partial(i, lane, mine);
  __syncthreads();
  if (i < n && lane == 0) finish(i, static_cast<const double*>(lanes + 8 * local * K));
}

// Thread t of block b folds items b*threads + t, then + blocks*threads, ... in order; then the
// block's threads are combined as a binary tree of fixed shape.
template <class T, class Map, class Combine>
__global__ void reduce_kernel(std::size_t n, T identity, Map map, Combine combine, T* out) {
  extern __shared__ __align__(16) unsigned char raw[];  // T: Vec3, Bounds, ContactSums (8-byte members)
  T* shared = reinterpret_cast<T*>(raw);
  T acc = identity;
  for (std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += static_cast<std::size_t>(gridDim.x) * blockDim.x) {
    acc = combine(acc, map(i));
  }
  shared[threadIdx.x] = acc;
  __syncthreads();
  for (int s = blockDim.x / 2; s > 0; s /= 2) {
    if (threadIdx.x < s) shared[threadIdx.x] = combine(shared[threadIdx.x], shared[threadIdx.x + s]);
    __syncthreads();
  }
  if (threadIdx.x == 0) out[blockIdx.x] = shared[0];
}

template <class T>
struct Read {
  const T* v;
  __host__ __device__ T operator()(std::size_t i) const { return v[i]; }
};

__global__ inline void zero_first_kernel(std::uint64_t* out) { out[0] = 0; }
__global__ inline void zero_first32_kernel(std::uint32_t* out) { out[0] = 0; }

}  // namespace cuda_detail

struct CudaExecutor {
  CudaExecutor() = default;
  CudaExecutor(const CudaExecutor&) = delete;
  CudaExecutor& operator=(const CudaExecutor&) = delete;
  ~CudaExecutor() { cudaFree(scratch_); }

  template <class T>
  class Buffer {
   public:
    Buffer() = default;
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    ~Buffer() { cudaFree(p_); }
    // The contents are not kept (every caller refills a buffer it grows); new memory is zeroed, as
    // the host executor's std::vector is (particles eroded before the backend started are never
    // written by it and must read as the CPU's zeros).
    void resize(std::size_t n) {
      if (n == n_) return;
      cudaFree(p_);
      p_ = nullptr;
      n_ = n;
      if (n) {
        cuda_check(cudaMalloc(&p_, n * sizeof(T)), "cudaMalloc");
        cuda_check(cudaMemset(p_, 0, n * sizeof(T)), "cudaMemset");
      }
    }
    std::size_t size() const { return n_; }
    T* data() { return p_; }
    const T* data() const { return p_; }
    void upload(const T* from, std::size_t n) {
      resize(n);
      if (n) cuda_check(cudaMemcpy(p_, from, n * sizeof(T), cudaMemcpyHostToDevice), "cudaMemcpy to the device");
    }
    void download(T* to, std::size_t n) const {
      if (n) cuda_check(cudaMemcpy(to, p_, n * sizeof(T), cudaMemcpyDeviceToHost), "cudaMemcpy from the device");
    }

   private:
    T* p_ = nullptr;
    std::size_t n_ = 0;
  };

  static std::string name() {
    cudaDeviceProp prop{};
    int device = 0;
    if (cudaGetDevice(&device) != cudaSuccess || cudaGetDeviceProperties(&prop, device) != cudaSuccess) return "CUDA";
    return std::string("CUDA ") + prop.name;
  }

  template <class F>
  void for_each(std::size_t n, F f) const {
    if (n == 0) return;
    const unsigned blocks = static_cast<unsigned>((n + cuda_detail::threads - 1) / cuda_detail::threads);
    cuda_detail::for_each_kernel<<<blocks, cuda_detail::threads>>>(n, f);
    cuda_check(cudaGetLastError(), "for_each");
  }

  template <int K, class Partial, class Finish>
  void for_each_with_lanes(std::size_t n, Partial partial, Finish finish) const {
    if (n == 0) return;
    const unsigned blocks = static_cast<unsigned>((n + cuda_detail::lane_items - 1) / cuda_detail::lane_items);
    cuda_detail::lanes_kernel<K><<<blocks, 8 * cuda_detail::lane_items>>>(n, partial, finish);
    cuda_check(cudaGetLastError(), "for_each_with_lanes");
  }

  template <class T, class Map, class Combine>
  T reduce(std::size_t n, T identity, Map map, Combine combine) const {
    if (n == 0) return identity;
    const std::size_t wanted = (n + cuda_detail::threads - 1) / cuda_detail::threads;
    const int blocks = static_cast<int>(wanted < cuda_detail::max_blocks ? wanted : cuda_detail::max_blocks);
    T* partial = static_cast<T*>(scratch((blocks + 1) * sizeof(T)));
    const std::size_t shared = cuda_detail::threads * sizeof(T);
    cuda_detail::reduce_kernel<<<blocks, cuda_detail::threads, shared>>>(n, identity, map, combine, partial);
    cuda_detail::reduce_kernel<<<1, cuda_detail::threads, shared>>>(static_cast<std::size_t>(blocks), identity,
                                                                   cuda_detail::Read<T>{partial}, combine,
                                                                   partial + blocks);
    T result;
    cuda_check(cudaMemcpy(&result, partial + blocks, sizeof(T), cudaMemcpyDeviceToHost), "reduce");
    return result;
  }

  // out[0] = 0, out[i + 1] = Σ_{k ≤ i} in[k] (CUB's inclusive scan, integers: exact).
  void exclusive_scan(const std::uint32_t* in, std::uint64_t* out, std::size_t n) const {
    cuda_detail::zero_first_kernel<<<1, 1>>>(out);
    scan(in, out + 1, n);
  }
  void exclusive_scan32(const std::uint32_t* in, std::uint32_t* out, std::size_t n) const {
    cuda_detail::zero_first32_kernel<<<1, 1>>>(out);
    scan(in, out + 1, n);
  }

  template <class T>
  static T read(const Buffer<T>& b, std::size_t i) {
    T v;
    cuda_check(cudaMemcpy(&v, b.data() + i, sizeof(T), cudaMemcpyDeviceToHost), "cudaMemcpy (read)");
    return v;
  }

 private:
  template <class Out>
  void scan(const std::uint32_t* in, Out* out, std::size_t n) const {
    if (n == 0) return;
    std::size_t bytes = 0;
    cuda_check(cub::DeviceScan::InclusiveSum(nullptr, bytes, in, out, static_cast<int>(n)), "scan (size)");
    // (Never a null buffer: CUB takes a null one for a size query and would not scan.)
    cuda_check(cub::DeviceScan::InclusiveSum(scratch(bytes < 16 ? 16 : bytes), bytes, in, out, static_cast<int>(n)), "scan");
  }

  // Scratch device memory for the reductions and scans, grown when needed and kept: no allocation
  // per step once the largest has been seen.
  void* scratch(std::size_t bytes) const {
    if (bytes > scratch_bytes_) {
      cudaFree(scratch_);
      scratch_ = nullptr;
      scratch_bytes_ = 0;
      cuda_check(cudaMalloc(&scratch_, bytes), "cudaMalloc (scratch)");
      scratch_bytes_ = bytes;
    }
    return scratch_;
  }
  mutable void* scratch_ = nullptr;
  mutable std::size_t scratch_bytes_ = 0;
};

}  // namespace scribesph::gpu
