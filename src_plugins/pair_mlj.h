/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: modified Lennard-Jones (MLJ) fluid-grain interaction
   of Vetsch (2012), section 4.4 and appendix A.3. Documentation: pair_mlj.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(mlj,PairMLJ);
// clang-format on
#else

#ifndef LMP_PAIR_MLJ_H
#define LMP_PAIR_MLJ_H

#include "pair.h"

namespace LAMMPS_NS {

class PairMLJ : public Pair {
 public:
  PairMLJ(class LAMMPS *);
  ~PairMLJ() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;

  // MLJ force (4.116) in the centre-distance variable x = delta + r_s, with
  // R = D_w + r_s (cut-off) and r0 = d_w0 + r_s (zero of the force); positive = repulsive.
  static double mlj_force(double x, double R, double r0, double k);
  // potential energy V(x) = int_x^R F dx', zero at the cut-off, F = -dV/dx
  static double mlj_energy(double x, double R, double r0, double k);

 protected:
  double **kstiff;    // k: force at r_ij = 0, i.e. x = 0 (the grain centre) [N]
  double **d0;        // d_w0: distance of zero force from the grain surface [m]
  double **dcut;      // D_w: cut-off distance from the grain surface [m]
  double **muv;       // mu_v: viscous friction coefficient [-]
  double **eta;       // friction slope [s/m]
  double **damp;      // normal damping coefficient [N s/m]
  double **kscale;    // per-pair multiplier on k (set through extract, e.g. by a calibration)
  double *maxrad;     // largest radius per type (for the neighbour cut-off)

  void allocate();
  // stiffness k of the contact of i and j (mlj: the pair coefficient; mlj/pressure: from the fluid pressure)
  virtual double stiffness_of(int i, int j, int itype, int jtype, double rs);
  int contact_keyword(int iarg, int narg, char **arg, const char *style, double &mu, double &eta_, double &dmp);
  void contact(int i, int j, int itype, int jtype, double delx, double dely, double delz, double r, double R,
               double r0, double k, int eflag, int nlocal, int newton_pair);
};

}    // namespace LAMMPS_NS

#endif
#endif
