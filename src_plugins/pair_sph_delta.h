/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: density diffusion (delta-SPH) as an overlay term to
   pair sph/taitwater. Documentation: pair_sph_delta.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/delta,PairSPHDelta);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_DELTA_H
#define LMP_PAIR_SPH_DELTA_H

#include "pair.h"

#include <cmath>

namespace LAMMPS_NS {

class PairSPHDelta : public Pair {
 public:
  enum { MOLTENI = 0, ANTUONO = 1, FOURTAKAS = 2 };
  enum { PAIRWISE = 1, GLOBAL = 2 };

  PairSPHDelta(class LAMMPS *);
  ~PairSPHDelta() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 protected:
  int variant;        // MOLTENI, ANTUONO or FOURTAKAS
  int dissipative;    // 0, PAIRWISE (sign-limited antisymmetric flux) or GLOBAL (energy-raising pairs scaled)
  double *dpos, *dneg;           // GLOBAL: per atom, the contributions of energy-raising / other pairs
  double power_pos, power_neg;   // GLOBAL: their elastic-energy rates on this processor [W]
  double lambda;                 // GLOBAL: the factor of the last step
  int commstage;                 // 0: reverse comm of renorm (ANTUONO), 1: of dpos, dneg
  double tait_p(double r, double c0) const
  {
    const double b = c0 * c0 * rho0ref / gamma;
    const double x = r / rho0ref;
    if (gamma == 7.0) {
      const double x3 = x * x * x;
      return b * (x3 * x3 * x - 1.0);
    }
    return b * (pow(x, gamma) - 1.0);
  }
  double grav[3];     // gravity vector (FOURTAKAS) [m/s^2]
  double rho0ref;     // reference density (FOURTAKAS) [kg/m^3]
  double gamma;       // Tait exponent (FOURTAKAS)
  double ser[6];      // Taylor coefficients of (1 + a)^(1/gamma) - 1 (FOURTAKAS)

  double **cut;       // kernel support radius h [m]
  double **delta;     // delta coefficient [-]
  double **csound;    // c0 [m/s]
  double **kfac, **dcoef, **agam;   // per type pair, set each step: Lucy dW/dr / (h - r)^2, delta h c0 / 2, gamma / c0^2

  int nmax;           // size of the per-atom work arrays
  double **renorm;    // per atom: 6 symmetric entries of A, 3 of b (ANTUONO)
  double **grad;      // per atom: renormalised density gradient (ANTUONO)

  void allocate();
  void grow_work();
  double *vol;        // per atom: volume m/rho (owned and ghosts)
  void gradient_pass();
  void volumes();
  void tables();
  template <int DIM> void gradient_loop();
  template <int DIM, int VARIANT> void diffusion_loop();
};

}    // namespace LAMMPS_NS

#endif
#endif
