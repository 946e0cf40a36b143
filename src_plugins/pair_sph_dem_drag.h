/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: unresolved (mesoscale) two-way SPH-DEM coupling of
   grains smaller than or similar to the SPH particles: pressure-gradient
   (buoyancy) and Dallavalle drag force on each grain, the reaction spread
   over the fluid by the kernel weights. Documentation: pair_sph_dem_drag.md
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sph/dem/drag,PairSPHDEMDrag);
// clang-format on
#else

#ifndef LMP_PAIR_SPH_DEM_DRAG_H
#define LMP_PAIR_SPH_DEM_DRAG_H

#include "pair.h"

#include <vector>

namespace LAMMPS_NS {

class PairSPHDEMDrag : public Pair {
 public:
  // per-grain sums of pass 1 (reverse-communicated with newton on)
  enum { S = 0, SVX, SVY, SVZ, SP, GPX, GPY, GPZ, G0X, G0Y, G0Z, SRHO, SNU, MXX, MYY, MZZ, MXY, MXZ, MYZ, SPHI,
         GVXX, GVXY, GVXZ, GVYX, GVYY, GVYZ, GVZX, GVZY, GVZZ,   // GV_ab: sum V_j v_j,a grad_b W
         SA, SAVX, SAVY, SAVZ, NSUM };   // exposure: sum w_j, sum w_j v_j over the fluid atoms above the plane
  static constexpr double SMIN = 1.0e-6;   // no force on a grain with a smaller Shepard sum

  PairSPHDEMDrag(class LAMMPS *);
  ~PairSPHDEMDrag() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void *extract_peratom(const char *, int &) override;

  // C_D |u_r| of the Dallavalle drag, C_D = (0.63 + 4.8 / sqrt(Re))^2, Re = 2 r |u_r| / nu, written as
  // (0.63 sqrt|u_r| + 4.8 sqrt(nu / 2r))^2: regular at u_r = 0 (the Stokes-like limit 23.04 nu / 2r)
  static double cd_times_speed(double speed, double radius, double nu);
  // Di Felice's (1994) hindrance: the drag of a grain among others at the fluid fraction eps is the single
  // grain's times eps^-chi, chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2); eps is kept >= EPS_MIN
  static double difelice_factor(double eps, double speed, double radius, double nu);
  // the 3D-equivalent fluid fraction of a 2D packing of discs at area fraction phi: 1 - 2 / sqrt(pi sqrt 3) phi^1.5
  static double eps_of_disc_fraction(double phi);
  static double exposed_fraction(double y, double r, int dim);
  static constexpr double EPS_MIN = 0.2;
  // keyword fluctuations: a zero-mean, unit-variance random process of time tau = t / T for one grain (tag) and
  // one component, the sum of NMODES cosines sqrt(2 / NMODES) cos(w_k tau + phi_k) whose phases are uniform and
  // whose frequencies are Cauchy-distributed (truncated at W_MAX): autocorrelation ~ exp(-|tau|), the spectrum of
  // an Ornstein-Uhlenbeck process. Stateless: a function of (seed, tag, component, tau) only, so the same on any
  // number of ranks and after a restart.
  static double unit_process(long long seed, long long tag, int component, double tau);
  static constexpr int NMODES = 32;
  static constexpr double W_MAX = 100.0;
  // Nezu & Nakagawa (1993): u'/u* = 2.30 exp(-xi), v'/u* = 1.63 exp(-xi), w'/u* = 1.27 exp(-xi), xi = y / H
  static constexpr double D_U = 2.30, D_V = 1.63, D_W = 1.27, KAPPA = 0.41;
  // the fluctuation (along x, the lateral axis, the bed-normal axis) at height y above the bed of a grain of
  // radius r: amplitudes of Nezu & Nakagawa, decaying as exp(y / (fd 2r)) below the bed, the streamwise and
  // bed-normal components correlated so that -<u'w'> = u*^2 (1 - xi) (the shear stress of uniform flow), time
  // scale ft kappa 2r / u* (ft, fd: keywords time_factor, decay_factor; 1 by default)
  static void fluctuation(long long seed, long long tag, double t, double y, double r, double ustar,
                          double depth, double ft, double fd, int dim, double *du);

 protected:
  int react_all;      // 1: the water takes -F (drag and pressure-gradient force); 0: -F_drag only (model B)
  int hindrance;      // 1: Di Felice's hindrance from the local solid fraction (pass 0)
  double lift;        // C_L of the shear lift 0.5 rho C_L A (u_top^2 - u_bottom^2) (Wiberg & Smith 1985); 0: none
  double layer;       // > 0: bin width [m] of the water's velocity profile along layer_axis over the whole domain,
                      // which the drag and the lift then take at the grain's height (keyword layer); 0: the kernel's
  int layer_axis;     // 0, 1, 2 = x, y, z; -1: the default (y in 2D, z in 3D)
  double fl_ustar;    // keyword fluctuations: friction velocity u* [m/s] (> 0: on), bed level, flow depth [m],
  double fl_bed, fl_depth;    // seed of the random modes
  long long fl_seed;
  double fl_time, fl_decay;   // keywords time_factor, decay_factor: the time scale / kappa d / u*, the decay length
  double drag_factor;  // keyword drag_factor: the drag (not the lift, not the pressure gradient) times F
  int exposure;        // keyword exposure: 1 = the drag split at the zero plane (sheltering)
  double exposure_plane;    // the zero plane's height along the bed-normal axis [m]
                              // into the bed / d (1 by default)
  std::vector<double> profile;     // per bin: sum V_j, sum V_j v_j (x, y, z) of the fluid atoms (all ranks)
  std::vector<char> fluid_type;    // per type: 1 if it is in a pair of this style (a fluid atom when radius 0)
  int comm_what;      // which per-atom array the forward / reverse communication carries (COMM_*)
  enum { COMM_SUMS, COMM_REACT, COMM_PHI };
  double *phif;       // per atom (fluid): sum over grains of V_g W, the solid fraction at the fluid atom
  int corrected;      // 1: pressure gradient renormalised by [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1
  double **cut;       // kernel support radius H [m]
  double **rho0;      // Tait reference density [kg/m^3]
  double **csound;    // Tait sound speed c0 [m/s]
  double **visc;      // kinematic viscosity nu [m^2/s]
  double **bcoef;     // per type pair (init_one): Tait B = c0^2 rho0 / 7 [Pa]

  int nmax;           // size of the per-atom work arrays
  double **sums;      // per atom (grains): the NSUM sums of pass 1
  double **react;     // per atom (grains): F_i / S_i, the reaction per unit weight (forward-communicated);
                      // with exposure columns 0-2 for the fluid atoms above the plane, 3-5 for those below
  double **fwater;    // per atom (owned grains): the water's force F_i of the last step (fix pair "force")
  double **fluct;     // per atom (owned grains): the fluctuation added to the water's velocity (fix pair
                      // "fluctuation"; 0 without the keyword)

  void allocate();
  void grow_work();
  // 1 if atom a is the grain and b the fluid atom of the pair, 0 if the other way round, -1 if neither
  int grain_first(int a, int b) const;
  void renormalise(const double *s, int dim, double &gx, double &gy, double &gz);
  // keyword layer: the profile's bins from every rank's fluid atoms; the profile's velocity at height z into u
  // (linear between the centres of the bins that hold water); returns 0, u unchanged, where neither bin holds any
  void layer_profile(int axis);
  int layer_velocity(double z, int axis, double *u) const;
  enum { GRAIN_OWNS, FLUID_OWNS };
  template <class F> void each_pair(int owner, F &&fn);
  void exposure_force(int i, const double *s, double frac, double vi, double ai, double rho0e, double nue,
                      const double *flift, const double *gp, int dim, int axis);
};

}    // namespace LAMMPS_NS

#endif
#endif
