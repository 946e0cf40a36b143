/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: Monaghan (2000) artificial stress against the tensile
   instability, as an overlay term to pair sph/taitwater.
   Documentation: pair_sph_artstress.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/artstress,PairSPHArtStress);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_ARTSTRESS_H
#define LMP_PAIR_SPH_ARTSTRESS_H

#include "pair.h"

namespace LAMMPS_NS {

class PairSPHArtStress : public Pair {
 public:
  PairSPHArtStress(class LAMMPS *);
  ~PairSPHArtStress() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  double init_one(int, int) override;

  // Lucy kernel W(r) with support h in dim dimensions
  static double lucy_w(double r, double h, int dim);

 protected:
  double *rho0;       // reference density per type [kg/m^3]
  double *B;          // Tait coefficient c0^2 rho0 / 7 per type [Pa]
  double **cut;       // kernel support radius h [m]
  double **epsneg;    // epsilon_s for negative pressure (4.30) [-]
  double **epspos;    // coefficient for positive pressures (4.31) [-]
  double **expn;      // exponent n (4.28) [-]
  double **dsp;       // initial particle spacing ds [m]
  double **wds;       // 1 / W(ds, h) [m^dim] (set in init_one)

  void allocate();
};

}    // namespace LAMMPS_NS

#endif
#endif
