/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: no-slip surface of moving SPH boundary particles in the
   viscous term only (overlay to sph/taitwater or sph/taitwater/morris).
   Documentation: pair_sph_noslip.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/noslip,PairSPHNoslip);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_NOSLIP_H
#define LMP_PAIR_SPH_NOSLIP_H

#include "pair.h"

#include <string>

namespace LAMMPS_NS {

class PairSPHNoslip : public Pair {
 public:
  PairSPHNoslip(class LAMMPS *);
  ~PairSPHNoslip() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;

 protected:
  std::string fixid;      // fix sph/moving ... noslip viscous: its group = the wall particles, its vwall
  class Fix *wallfix;
  int wallbit;
  int model;              // 0: Monaghan artificial viscosity (sph/taitwater), 1: Morris (sph/taitwater/morris)
  double **cut;           // kernel support h [m]
  double **visc;          // alpha (model 0) or mu [Pa s] (model 1)
  double **csum;          // c_i + c_j [m/s] (model 0)
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
