#pragma once
// Ensembles (docs/studies.md, "Ensembles"): each variant of a study run as `realisations` microstructure
// realisations `<variant>_r<k>`, k from 1. Realisation k's values derive from the master seed alone,
// so realisation k of every variant has the same fibre offset and seeds (common random numbers: the
// differences between variants pair up realisation by realisation), and they are written into the
// run's resolved case.toml as ordinary case keys, so one realisation reruns alone.
//
//   fiber_offset  workpiece.fibers.offset += pitch · (u_k, v_k): the Halton points of bases 2 and 3,
//                 u_k = frac(c_u + φ_2(k - 1)), v_k = frac(c_v + φ_3(k - 1)) (φ_b the radical inverse,
//                 c_u, c_v random shifts in [0, 1)): stratified over one pitch (the first 2^m values
//                 of u, and the first 3^m of v, lie one in each stratum of width 1/2^m, 1/3^m), and
//                 the first n realisations are the same whatever n, so an ensemble grows without
//                 rerunning what it has. Any two offsets must lie at least one (fine) spacing apart
//                 on the torus of the pitch, or the study is refused
//   pore_seed     workpiece.porosity.seed = a 31-bit hash of (seed, k)
//   jitter        workpiece.jitter = { amplitude = ensemble.jitter, seed = another hash of (seed, k) }
#include <array>
#include <string>
#include <vector>

#include "setup/case.hpp"
#include "study/study_file.hpp"

namespace scribesph::study {

struct Realisation {
  int k = 0;                                  // from 1
  std::array<double, 2> offset_fraction{};    // of the pitch, each in [0, 1)
  unsigned long long pore_seed = 0, jitter_seed = 0;
};

// The n realisations of an ensemble, the same for every variant.
std::vector<Realisation> make_realisations(const Ensemble& e);

// InputError (without the file: the caller adds the study file and the variant) when `c` (a variant's
// resolved case) lacks what `vary` needs: fiber_offset without fibres or with two offsets closer
// than a spacing, pore_seed without pores. Once per variant, before its realisations.
void check_realisations(const Ensemble& e, const setup::Case& c);

// The --set arguments that make `c` (a variant's resolved case, checked) realisation `r`.
std::vector<std::string> realisation_set(const Ensemble& e, const Realisation& r, const setup::Case& c);

}  // namespace scribesph::study
