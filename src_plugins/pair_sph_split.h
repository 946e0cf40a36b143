/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: removes the hydrostatic part of the pressure from the
   SPH momentum equation of pair sph/taitwater (overlay term).
   Documentation: pair_sph_split.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/split,PairSPHSplit);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_SPLIT_H
#define LMP_PAIR_SPH_SPLIT_H

#include "pair.h"
#include "sph_common.h"

namespace LAMMPS_NS {

class PairSPHSplit : public Pair {
 public:
  PairSPHSplit(class LAMMPS *);
  ~PairSPHSplit() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;

 protected:
  sph_common::Column column;
  double **cut;    // kernel support h [m] (as in sph/taitwater)
  double *hrho;    // per atom p_H / rho^2 of this step
  int nmax;
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
