#pragma once
// Memory first: what a run of a case will hold, estimated from the counts of a WorkpieceCensus
// before a particle exists, and what the machine has to give, so that `scribesph run` refuses a case
// that cannot fit instead of being killed by the kernel minutes later (docs/running.md).
//
// The estimate is the run's steady state, the largest it gets (a graded block's for its cubes, before
// the pores: setup::graded_layout):
//   - the solver: sph::Solver::planned_memory_bytes for the particles and the neighbour-list entries,
//     the entries counted as every particle having the neighbours of one deep inside the block (the
//     lattice offsets closer than the list radius 2h (1 + skin)): an upper bound, surface particles
//     have fewer;
//   - the grain's contact: two vectors and a double per particle (GrainContact's tractions,
//     forces and spring energies);
//   - the outputs: the frame writer's fields (4 doubles, an int and two bytes a particle) and the
//     checkpoint's copy of the neighbour build positions and mask (25 bytes);
//   - the process itself (the program, its libraries, the tables): 16 MB (a refused run peaks at 7 MB).
// The set-up's temporary arrays (positions, faces and flags of the lattice, 27 bytes a lattice
// point) are freed before the neighbour lists exist and never add to this peak.
// A test compares the estimate with the peak resident memory of a run (tests/python/test_big_cases.py).
#include <cstddef>
#include <optional>
#include <string>

#include "setup/case.hpp"
#include "setup/census.hpp"

namespace scribesph::driver {

struct MemoryEstimate {
  std::size_t particles = 0;
  std::size_t neighbours_per_particle = 0;  // the interior particle's list length
  double solver_bytes = 0.0;
  double contact_bytes = 0.0;
  double output_bytes = 0.0;
  double process_bytes = 0.0;

  double total_bytes() const { return solver_bytes + contact_bytes + output_bytes + process_bytes; }
  double bytes_per_particle() const { return particles ? (total_bytes() - process_bytes) / static_cast<double>(particles) : 0.0; }
};

MemoryEstimate estimate_memory(const setup::Case& c, const setup::WorkpieceCensus& census);

// The memory this process may still take: the smaller of the kernel's MemAvailable (/proc/meminfo)
// and, inside a control group with a limit (cgroup v2 memory.max, or v1 memory.limit_in_bytes),
// that limit less what the group already uses. `source` names where the figure came from.
struct AvailableMemory {
  std::optional<double> bytes;  // none where neither is readable (then nothing is refused)
  std::string source;
};
AvailableMemory available_memory();

// The same from given files (for tests): the text of /proc/meminfo, and of the cgroup limit and
// usage files ("max" for no limit), each empty when absent.
AvailableMemory available_memory_from(const std::string& meminfo, const std::string& cgroup_limit,
                                      const std::string& cgroup_usage);

// Throws InputError naming c.source and workpiece.spacing when the estimate is above what is
// available (unless `force`), with both figures and what to do; nothing is written. Refuses in any
// case, `force` or not, more particles than the solver's 32-bit particle indices can number.
void check_memory(const setup::Case& c, const MemoryEstimate& estimate, const AvailableMemory& available, bool force);

std::string bytes_text(double bytes);  // "1.23 GB", "456 MB"

}  // namespace scribesph::driver
