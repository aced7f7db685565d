#pragma once
// Errors in a distributed run (docs/mpi.md, Faults). A step that may fail on some processes only
// (preparing the output folder on rank 0, building the model) runs under agree(): if it throws
// anywhere, every process throws the same error, the lowest failing process's, so that the run
// ends everywhere with one message and one exit code instead of leaving processes waiting in a
// collective. main prints a shared error once, on rank 0; any other error on one process is
// printed there and ends all processes through MPI_Abort. On one process agree() runs the step as
// it is, and its error reaches the caller unchanged.
#include <functional>
#include <string>

#include "parallel/comm.hpp"

namespace scribesph::parallel {

enum class ErrorKind { none = 0, input = 1, run = 2, internal = 3, interrupted = 4 };

void agree(const Comm& comm, const std::function<void()>& step);

// Throws on every process the error `kind` with `message`, marked as shared (all processes must
// call it alike).
[[noreturn]] void throw_shared(ErrorKind kind, const std::string& message);

// Whether the exception being handled was thrown alike on every process.
bool error_is_shared();

}  // namespace scribesph::parallel
