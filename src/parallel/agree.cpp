#include "parallel/agree.hpp"

#include <exception>
#include <stdexcept>

#include "core/error.hpp"

namespace scribesph::parallel {
namespace {
bool shared_error = false;
}  // namespace

void throw_shared(ErrorKind kind, const std::string& message) {
  shared_error = true;
  switch (kind) {
    case ErrorKind::input: throw InputError(message);
    case ErrorKind::run: throw RunError(message);
    case ErrorKind::interrupted: throw RunInterrupted(message);
    default: throw std::runtime_error(message);
  }
}

bool error_is_shared() { return shared_error; }

void agree(const Comm& comm, const std::function<void()>& step) {
  if (comm.size() == 1) {  // nothing to agree on: the error as it was thrown
    step();
    return;
  }
  ErrorKind kind = ErrorKind::none;
  std::string message;
  try {
    step();
  } catch (const InputError& e) {
    kind = ErrorKind::input;
    message = e.what();
  } catch (const RunInterrupted& e) {
    kind = ErrorKind::interrupted;
    message = e.what();
  } catch (const RunError& e) {
    kind = ErrorKind::run;
    message = e.what();
  } catch (const std::exception& e) {
    kind = ErrorKind::internal;
    message = e.what();
  }
  const std::uint64_t none = static_cast<std::uint64_t>(comm.size());
  const std::uint64_t first = comm.min(kind == ErrorKind::none ? none : static_cast<std::uint64_t>(comm.rank()));
  if (first == none) return;
  const int from = static_cast<int>(first);
  int code = static_cast<int>(kind);
  comm.broadcast(code, from);
  comm.broadcast(message, from);
  throw_shared(static_cast<ErrorKind>(code), message);
}

}  // namespace scribesph::parallel
