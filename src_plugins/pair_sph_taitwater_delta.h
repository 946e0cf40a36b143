/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: sph/taitwater and the single-pass density diffusion of
   sph/delta (molteni, fourtakas) in one neighbour loop.
   Documentation: pair_sph_taitwater_delta.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/taitwater/delta,PairSPHTaitwaterDelta);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_TAITWATER_DELTA_H
#define LMP_PAIR_SPH_TAITWATER_DELTA_H

#include "pair_sph_delta.h"
#include "sph_common.h"

namespace LAMMPS_NS {

class PairSPHTaitwaterDelta : public PairSPHDelta {
 public:
  PairSPHTaitwaterDelta(class LAMMPS *);
  ~PairSPHTaitwaterDelta() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  double init_one(int, int) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

 protected:
  double *rho0t;      // per type: Tait reference density [kg/m^3]
  double *c0t;        // per type: speed of sound [m/s]
  double *bt;         // per type: Tait B = c0^2 rho0 / 7 [Pa]
  double **visc;      // per type pair: Monaghan's alpha as in sph/taitwater [-] (morris: mu [Pa s])
  double **mvisc, **meps;    // per type pair: alpha (c0_i + c0_j) h [m^2/s] and 0.01 h^2 [m^2] (init_one)
  double *prho;       // per atom: p / rho^2 (owned and ghosts)
  int nmaxp;
  int morris;         // 1: Morris' physical viscosity (sph/taitwater/morris) instead of Monaghan's
  int eddy;           // 1: add pair sph/mixing_length's eddy viscosity in this loop
  int split;          // 1: the pairs act with p - p_R (pair sph/split's column, keyword split)
  sph_common::Column column;   // split: the still column whose pressure p_R is taken out
  double eddy_seen;   // sph/mixing_length's compute count at this style's last compute
  double *nut;        // its per-atom nu_t (owned and ghosts) [m^2/s]
  double **ecut;      // its support per type pair (0: no eddy viscosity) [m]
  sph_common::ShiftSums shift;    // fix sph/shift's first-pass sums, added in this loop while active (sums pair)

  void allocate_tait();
  void eddy_setup();
  template <int VARIANT> void dispatch();
  template <int VARIANT, int MORRIS, int EDDY, int LIMIT> void loop();
};

}    // namespace LAMMPS_NS

#endif
#endif
