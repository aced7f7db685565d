#pragma once
// Inside the case reader: the readers of the sections that have files of their own
// (case_read_workpiece.cpp, case_read_grain.cpp), for read_case (case_reader.cpp).
#include <optional>
#include <string_view>
#include <vector>

#include "io/case_section.hpp"
#include "setup/case.hpp"

namespace scribesph::io::detail {

// The block x in [0, Lx], y in [-Ly/2, Ly/2], z in [-Lz, 0].
Box block_of(const setup::WorkpieceSettings& w);

// [workpiece] with its velocity regions, fibres and pores; `materials` are the case's materials,
// which the material keys must name.
setup::WorkpieceSettings read_workpiece(const std::optional<Section>& s, const Context& ctx,
                                        const std::vector<setup::MaterialSettings>& materials,
                                        double smoothing_factor);

// [tool], with the checks of the grain's placement against the block `w`.
setup::GrainSettings read_grain(const Section& t, const setup::WorkpieceSettings& w);
// The grains of the case into c.grains (c.workpiece read): the [tool] table, or the [[tools]] array
// of tables (each read as [tool], its keys named tools[k].KEY), not both.
void read_grains(const Section& root, setup::Case& c);


}  // namespace scribesph::io::detail
