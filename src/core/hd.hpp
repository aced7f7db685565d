#pragma once
// SCRIBESPH_HD marks a function that both the host (g++, OpenMP) and the CUDA backend (nvcc,
// src/gpu/) compile: the per-particle and per-pair physics is written once and runs on both
// (docs/gpu.md). Under nvcc it is __host__ __device__; elsewhere it is empty, so a build without
// CUDA sees plain inline functions.
#if defined(__CUDACC__)
#define SCRIBESPH_HD __host__ __device__
#else
#define SCRIBESPH_HD
#endif
