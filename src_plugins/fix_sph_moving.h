/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: SPH boundary particles moved by another fix (e.g. the
   surface particles of a rigid grain under fix rigid): sets their density
   (by continuity, or from the surrounding fluid's pressure) and hands their
   velocity to the SPH pair styles. Documentation: fix_sph_moving.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/moving,FixSPHMoving);
// clang-format on
#else

#ifndef LMP_FIX_SPH_MOVING_H
#define LMP_FIX_SPH_MOVING_H

#include "fix.h"
#include "sph_common.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHMoving : public Fix {
 public:
  FixSPHMoving(class LAMMPS *, int, char **);
  ~FixSPHMoving() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_force(int) override;
  void initial_integrate(int) override;
  void post_integrate() override;
  void pre_force(int) override;
  void final_integrate() override;
  void reset_dt() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;
  void *extract(const char *, int &) override;

 private:
  double dtf;
  static constexpr int NSUM = 6;
  int extrapolate;           // 0: continuity (like sph/stationary); 1: pressure from the fluid
  int noslip;                // with extrapolate: 1: vest = 2 v - <v_fluid> (no-slip surface in viscosity and
                             // continuity); 2 (noslip viscous): that velocity in vwall, for pair sph/noslip
  int fluidbit;              // group of the fluid particles the pressure is taken from
  double rho0, B, cut;       // Tait EOS of the fluid, kernel support
  double gvec[3];            // gravity acceleration (hydrostatic term of the extrapolation)
  int hydro;                 // 1: extrapolate p - p_H, add p_H at the surface particle (pair sph/split)
  double zs;                 // surface level of the hydrostatic column
  double pback;              // background pressure the split keeps in the pairs (keyword background)
  sph_common::Column column;
  class NeighList *list;
  double **vwall;            // noslip viscous: mirrored velocity 2 v - <v_fluid> per owned and ghost atom
  double **sums;             // per atom: sum W, sum p_f W, sum rho_f g.(r_b - r_f) W, sum vest_f W (3)
  int nmax;
  std::vector<int> pairs;    // (surface atom, fluid atom) index pairs of the half list within reach, in its order
  bigint pairs_build;        // neighbor->ncalls when pairs was collected (-1: never)
  void collect_pairs();
  void copy_velocity();
  void half_step_density();
  void extrapolate_density();
};

}    // namespace LAMMPS_NS

#endif
#endif
