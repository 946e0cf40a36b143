/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: fluid-wall interaction of Vetsch (2012), section 4.4,
   on a LAMMPS region: MLJ wall force (4.118/4.120) or kernel-gradient
   wall force (4.130-4.131), or the SPH pressure force of the missing
   boundary-particle rows (hydrostatic) on the particle (law kpress),
   viscous friction (4.133), normal damping (4.49).
   Documentation: fix_wall_mlj.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/mlj,FixWallMLJ);
// clang-format on
#else

#ifndef LMP_FIX_WALL_MLJ_H
#define LMP_FIX_WALL_MLJ_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWallMLJ : public Fix {
 public:
  FixWallMLJ(class LAMMPS *, int, char **);
  ~FixWallMLJ() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

  // kernel-gradient wall law (4.130-4.131) with A = alpha_g/(1+alpha_g) m_w 0.02 c_s^2:
  // F(delta) = A Gamma(q)/delta, q = delta/h; energy V = int_delta^{2h} F = A G(q)
  static double kgrad_force(double delta, double h, double A);
  static double kgrad_energy(double delta, double h, double A);
  // law kpress: d omega / ds of the Lucy kernel (support H) integrated over a plane at distance s,
  // omega(s) = int_plane W dA (dim 2: a line); <= 0, zero for s >= H
  static double lucy_plane_dgrad(double s, double H, int dim);

 protected:
  enum { MLJ, KGRAD, KPRESS };
  int law;
  char *idregion;
  class Region *region;
  double kstiff, d0, dcut;                    // law mlj: k [N], d_w0 [m], D_w [m]
  double m_w, rho_f, rho_w, hsm, c_s, kgA;    // law kgrad
  double kp_rho0, kp_B, kp_H, kp_ds, kp_mw, kp_g[3];    // law kpress: rho0, Tait B, support, row spacing,
  int kp_rows;                                          // boundary-particle mass, gravity; number of rows
  double kp_zs, kp_gmag, kp_up[3];                      // hydrostatic rows: surface level along up = -g/|g|
  static const int KP_NTAB = 4000;
  double kp_omega[KP_NTAB + 1];                         // omega(s), s = H i / KP_NTAB (energy)
  double kpress_omega(double s) const;
  double muv, eta, damp;                      // friction mu_v [-], eta [s/m]; damping d [N s/m]
  double cutoff;                              // interaction range from the wall [m]
  int outside_error;

  int eflag;
  double ewall[9], ewall_all[9];
};

}    // namespace LAMMPS_NS

#endif
#endif
