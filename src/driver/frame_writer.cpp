#include "driver/frame_writer.hpp"

#include <cmath>
#include <span>

#include "io/vtu_writer.hpp"

namespace scribesph::driver {
namespace fs = std::filesystem;

FrameWriter::FrameWriter(const fs::path& output_directory)
    : dir_(output_directory / "frames"), pvd_(output_directory / "frames.pvd") {
  fs::create_directories(dir_);
}

FrameWriter::FrameWriter(const fs::path& output_directory, std::size_t frames_written, double last_frame_time)
    : dir_(output_directory / "frames"),
      pvd_(io::PvdWriter::resume(output_directory / "frames.pvd", last_frame_time)),
      count_(frames_written),
      last_time_(last_frame_time) {
  fs::create_directories(dir_);
}

namespace {

// The frame's per-point arrays, computed for the first `points` particles.
struct FrameFields {
  std::vector<double> mises, pressure, plastic, damage;
  std::vector<std::uint8_t> failed, fixed;
  std::vector<std::int32_t> material, id;

  io::VtuFrame frame(const sph::Particles& p, std::size_t points, double time) {
    const std::size_t n = p.size();
    mises.resize(n); pressure.resize(n); plastic.resize(n); damage.resize(n);
    failed.resize(n); fixed.resize(n); material.resize(n);
    for (std::size_t i = 0; i < points; ++i) {
      const material::PointState& s = p.state[i];
      mises[i] = std::sqrt(1.5 * ddot(s.deviatoric_stress, s.deviatoric_stress));
      pressure[i] = s.pressure;
      plastic[i] = s.effective_plastic_strain;
      damage[i] = s.damage;
      failed[i] = (s.failed || p.is_eroded(i)) ? 1 : 0;
      fixed[i] = p.is_fixed(i) ? 1 : 0;
      material[i] = p.material[i];
    }
    io::VtuFrame f(p.position);
    f.add_scalar("material", std::span<const std::int32_t>(material))
        .add_vector("velocity", p.velocity)
        .add_scalar("pressure", std::span<const double>(pressure))
        .add_scalar("mises", std::span<const double>(mises))
        .add_scalar("plastic_strain", std::span<const double>(plastic))
        .add_scalar("damage", std::span<const double>(damage))
        .add_scalar("failed", std::span<const std::uint8_t>(failed))
        .add_scalar("fixed", std::span<const std::uint8_t>(fixed))
        .add_scalar("density", std::span<const double>(p.density))
        .set_time(time);
    return f;
  }
};

}  // namespace

void FrameWriter::write(const sph::Particles& p, double time) {
  const fs::path file = dir_ / io::frame_file_name(count_);
  FrameFields fields;
  fields.frame(p, p.size(), time).write(file);
  pvd_.add(time, file);
  ++count_;
  last_time_ = time;
}

std::vector<io::PointField> write_frame_piece(const fs::path& output_directory, const sph::Particles& p,
                                              std::size_t owned, double time, std::size_t index, int rank) {
  FrameFields fields;
  io::VtuFrame frame = fields.frame(p, owned, time);
  fields.id.resize(p.size());
  std::vector<std::size_t> mine(owned);
  for (std::size_t i = 0; i < owned; ++i) {
    fields.id[i] = static_cast<std::int32_t>(p.id[i]);
    mine[i] = i;
  }
  frame.add_scalar("id", std::span<const std::int32_t>(fields.id)).select(std::move(mine));
  frame.write(output_directory / "frames" / io::piece_file_name(index, rank));
  std::vector<io::PointField> written(frame.fields().begin(), frame.fields().end());
  for (io::PointField& f : written) f.data = nullptr;  // names and types only: the arrays go now
  return written;
}

void FrameWriter::add_pieces(double time, int ranks, std::span<const io::PointField> fields) {
  const fs::path file = dir_ / io::pvtu_file_name(count_);
  io::write_pvtu(file, fields, count_, ranks);
  pvd_.add(time, file);
  pieces_ = true;
  ++count_;
  last_time_ = time;
}

fs::path FrameWriter::last() const {
  if (!count_) return {};
  return dir_ / (pieces_ ? io::pvtu_file_name(count_ - 1) : io::frame_file_name(count_ - 1));
}

}  // namespace scribesph::driver
