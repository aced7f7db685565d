#pragma once
// Checkpoints: the complete state of a run in one binary file, from which `scribesph run --restart`
// continues bit-for-bit.
//
// Layout (format version 2; every number in the byte order of the machine that wrote it, which the
// reader checks):
//   prefix, 32 bytes, the same in every format version so that any version can be recognised:
//     0  magic "SCRSPHCK"            8 bytes
//     8  byte-order mark 0x01020304  uint32 (reads 0x04030201 on a machine of the other order)
//     12 format version              uint32
//     16 particle count              uint64
//     24 program-version length L    uint32
//     28 CRC-32 of bytes 0..27 and the version string   uint32
//   32   program version string      L bytes (git describe of the writer, for the messages)
//   payload: blocks, each tag (4 ASCII bytes) + length (uint64) + contents, in this order (arrays
//   as a uint64 count and the packed values; PointState field by field, its bool as one byte):
//     "CASE" resolved case text;  "SOLV" sph::SolverCheckpoint;  "PART" every sph::Particles array;
//     "GRAN" contact::GrainContactState, one per grain in the case's order (none without a grain),
//     each followed by "UNLD" once that grain has been released;  "OUTP" OutputBookkeeping
//     but its table_rows;  "ROWS" OutputBookkeeping::table_rows, a uint64 count and per entry the
//     file name (uint64 length + bytes) and the rows (uint64), only when it is not empty (the
//     tables of format version 2 are counted in OUTP: a run of only those writes no ROWS block)
//   trailer, 24 bytes: payload length (uint64), CRC-32 of the payload (uint32), 4 zero bytes,
//     end magic "SCRSPHND"
// The checksum is in a trailer so that the file is written in one pass without holding a second copy
// of the particles; a file cut short has no valid trailer and is refused as truncated.
//
// Writing goes through io::AtomicFile (temporary, fsync, rename, fsync of the folder): a crash or a
// full disk during a write leaves the previous checkpoint as it was. Reading refuses, with an
// InputError naming the file and the reason, anything that is not a complete checkpoint of this
// format version: wrong magic, other byte order, other version, header or payload checksum
// mismatch, truncation, inconsistent sizes.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "contact/grain_contact.hpp"
#include "sph/particles.hpp"
#include "sph/solver.hpp"

namespace scribesph::io {

// 2: the grain's interface work (friction heat) joined the contact state. 3: the particles carry
// the dissipative and external parts of their acceleration and the external force's work on them
// (the energy account through the kicks, sph/kick_work.hpp), the grain its peak penetration; the
// grain's interface work left it (the account counts it from the particles). 4: the particles carry
// their smoothing length (a graded block's levels, docs/grading.md). 5: one GRAN block per grain
// ([[tools]], docs/grinding.md); a run of one grain writes the bytes of version 4 but for the number.
inline constexpr std::uint32_t checkpoint_format_version = 5;
// The file name a run writes its checkpoint under, inside its output folder.
inline constexpr std::string_view checkpoint_file_name = "checkpoint.bin";
// The file a run with output.final_state writes its end state under (the same format), from which
// `scribesph run --continue-from` starts another pass (docs/grinding.md).
inline constexpr std::string_view final_state_file_name = "final_state.bin";

// The data rows of one table at a checkpoint, by the table's file name: the count of a table beyond
// those with a field of OutputBookkeeping (driver/tables/table.hpp).
struct TableRows {
  std::string file;  // e.g. "my_table.csv", in the run's output folder
  std::uint64_t rows = 0;

  friend bool operator==(const TableRows&, const TableRows&) = default;
};

// Where the outputs stood when the checkpoint was written, filled and read by the driver: what it
// needs to continue each output exactly where the uninterrupted run would be. The checkpoint stores
// these values and knows nothing of their meaning.
struct OutputBookkeeping {
  std::uint64_t frames_written = 0;     // frames/frame_NNNNNN.vtu written, = index of the next one
  double last_frame_time = -1.0;        // s, time of the last frame written (-1: none)
  double next_frame_time = 0.0;         // s
  double next_sample_time = 0.0;        // s, next force/energy/probe sample
  std::uint64_t force_rows = 0;         // data rows in forces.csv at the checkpoint
  std::uint64_t energy_rows = 0;        // ... energy.csv
  std::uint64_t probe_rows = 0;         // ... probes.csv
  double next_checkpoint_time = 0.0;    // s of simulated time
  double peak_fn = 0.0;                 // N, running statistics for summary.json
  double peak_ft = 0.0;
  double sum_fn = 0.0;
  double sum_ft = 0.0;
  std::uint64_t force_samples = 0;
  double wall_seconds = 0.0;            // wall time spent before the checkpoint
  std::vector<TableRows> table_rows;    // the other tables' rows, one entry each (block "ROWS")

  friend bool operator==(const OutputBookkeeping&, const OutputBookkeeping&) = default;
};

// A checkpoint as read back.
struct Checkpoint {
  std::uint32_t format_version = 0;
  std::string program_version;  // of the program that wrote it
  std::string case_text;        // the resolved case (io::write_resolved_case)
  sph::Particles particles;
  sph::SolverCheckpoint solver;
  std::vector<contact::GrainContactState> grains;  // one per grain, in the case's order
  OutputBookkeeping output;
};

// Writes a checkpoint to `file` atomically. The particles are read in place, not copied. Throws
// RunError (from AtomicFile) when the file cannot be written; the previous file is then untouched.
void write_checkpoint(const std::filesystem::path& file, std::string_view case_text,
                      const sph::Particles& particles, const sph::SolverCheckpoint& solver,
                      std::span<const contact::GrainContactState* const> grains, const OutputBookkeeping& output);

// Reads and checks a checkpoint; InputError "<file>: not a usable checkpoint: <reason>" otherwise.
Checkpoint read_checkpoint(const std::filesystem::path& file);
// The same for the file's bytes already in memory; `file` names it in the messages.
Checkpoint parse_checkpoint(std::string_view bytes, const std::filesystem::path& file);

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib and PNG), continued from `crc`
// (0 for a fresh start): crc32(crc32(0, a), b) == crc32(0, a + b).
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace scribesph::io
