/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: MLJ fluid-grain interaction whose reference force follows
   the fluid particle's own pressure (Vetsch 2012, section 5.5 proposal).
   Documentation: pair_mlj_pressure.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(mlj/pressure,PairMLJPressure);
// clang-format on
#else

#ifndef LMP_PAIR_MLJ_PRESSURE_H
#define LMP_PAIR_MLJ_PRESSURE_H

#include "pair_mlj.h"

namespace LAMMPS_NS {

class PairMLJPressure : public PairMLJ {
 public:
  PairMLJPressure(class LAMMPS *);
  ~PairMLJPressure() override;
  void settings(int, char **) override;
  double stiffness_of(int i, int j, int itype, int jtype, double rs) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;

  // Tait pressure p = B ((rho/rho0)^7 - 1), B = c0^2 rho0 / 7
  static double tait_pressure(double rho, double rho0, double B);
  // reference force of one pair: max(p * ds^(dim-1), F_min)
  // (source hydrostatic: p = rho0 g (level - x[axis]) at the fluid particle's position instead of Tait)
  double reference_force(int itype, int jtype, double rho, const double *xf) const;
  // density and position that set the pressure of pair i-j (the smaller-radius partner; equal radii: the mean)
  void fluid_state(int i, int j, double &rhof, double *xf) const;
  // stiffness k that makes the law give exactly F_ref at the equilibrium gap psi_eq d_w0
  double stiffness(int itype, int jtype, double rs, double fref) const;

 protected:
  double **psieq;    // psi_eq = d_weq / d_w0 [-]
  double **area;     // ds^(dim-1): area (3D) / length (2D) a fluid particle presses on [m^(dim-1)]
  double **rho0;     // Tait rest density [kg/m^3]
  double **taitB;    // Tait B = c0^2 rho0 / 7 [Pa]
  double **fmin;     // floor of the reference force [N or N/m]
  double **hlevel;   // source hydrostatic: free-surface level [m] (hydro[i][j] = g, 0: Tait)
  double **hgrav;    // source hydrostatic: gravity magnitude [m/s^2]; 0 = source tait
  int **haxis;       // source hydrostatic: vertical axis 0/1/2
  int allocated_p;

  void allocate_p();
};

}    // namespace LAMMPS_NS

#endif
#endif
