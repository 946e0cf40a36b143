/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: the body force of the hydrostatic pressure that
   pair sph/split takes out of the SPH pairs: -m grad p_H / rho on fluid
   particles, or the buoyancy of the submerged part of a grain sphere.
   Documentation: fix_sph_hydrostatic.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/hydrostatic,FixSPHHydrostatic);
// clang-format on
#else

#ifndef LMP_FIX_SPH_HYDROSTATIC_H
#define LMP_FIX_SPH_HYDROSTATIC_H

#include "fix.h"
#include "sph_common.h"

namespace LAMMPS_NS {

class FixSPHHydrostatic : public Fix {
 public:
  FixSPHHydrostatic(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;

 private:
  sph_common::Column column;
  int grain;              // 1: buoyancy of the submerged volume of each atom's sphere (circle in 2D)
  double ftotal[3], ftotal_all[3];
  int force_flag;
};

}    // namespace LAMMPS_NS

#endif
#endif
