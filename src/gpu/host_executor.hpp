#pragma once
// The host executor: the CUDA backend's algorithms (gpu/backend.hpp) run on the CPU, one item after
// the other, so that the CPU test suite exercises the backend's own code and compares it with the
// CPU solver (tests/gpu/). Each primitive has the same contract as the CUDA executor's
// (gpu/cuda_executor.cuh); where a reduction's order differs (serial here, a fixed-shape tree
// there) the contract says so, and docs/gpu.md gives what that changes.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace scribesph::gpu {

struct HostExecutor {
  // A device array: here a std::vector.
  template <class T>
  class Buffer {
   public:
    void resize(std::size_t n) { v_.resize(n); }
    std::size_t size() const { return v_.size(); }
    T* data() { return v_.data(); }
    const T* data() const { return v_.data(); }
    void upload(const T* from, std::size_t n) { v_.assign(from, from + n); }
    void download(T* to, std::size_t n) const {
      for (std::size_t i = 0; i < n; ++i) to[i] = v_[i];
    }

   private:
    std::vector<T> v_;
  };

  static std::string name() { return "host (the CUDA backend's code on the CPU, one item at a time)"; }

  // f(i) for i in [0, n).
  template <class F>
  void for_each(std::size_t n, F f) const {
    for (std::size_t i = 0; i < n; ++i) f(i);
  }

  // Per item i: partial(i, lane, out) for the eight lanes (out: K doubles each, lane-major), then
  // finish(i, lanes) with the 8 x K partials. On the GPU the eight lanes are eight threads.
  template <int K, class Partial, class Finish>
  void for_each_with_lanes(std::size_t n, Partial partial, Finish finish) const {
    double lanes[8 * K];
    for (std::size_t i = 0; i < n; ++i) {
      for (int lane = 0; lane < 8; ++lane) partial(i, lane, lanes + K * lane);
      finish(i, static_cast<const double*>(lanes));
    }
  }

  // combine(...combine(combine(identity, map(0)), map(1))..., map(n-1)): serial, in index order.
  template <class T, class Map, class Combine>
  T reduce(std::size_t n, T identity, Map map, Combine combine) const {
    T acc = identity;
    for (std::size_t i = 0; i < n; ++i) acc = combine(acc, map(i));
    return acc;
  }

  // out[0] = 0, out[i + 1] = out[i] + in[i] (n + 1 entries).
  void exclusive_scan(const std::uint32_t* in, std::uint64_t* out, std::size_t n) const {
    out[0] = 0;
    for (std::size_t i = 0; i < n; ++i) out[i + 1] = out[i] + in[i];
  }

  // The same with 32-bit sums (cell starts: at most n).
  void exclusive_scan32(const std::uint32_t* in, std::uint32_t* out, std::size_t n) const {
    out[0] = 0;
    for (std::size_t i = 0; i < n; ++i) out[i + 1] = out[i] + in[i];
  }

  // A value computed on the device, to the host.
  template <class T>
  static T read(const Buffer<T>& b, std::size_t i) {
    return b.data()[i];
  }
};

}  // namespace scribesph::gpu
