/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: make the SPH velocity estimate of ghost atoms consistent
   at every run set-up. Documentation: fix_sph_vestsync.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/vestsync,FixSPHVestSync);
// clang-format on
#else

#ifndef LMP_FIX_SPH_VESTSYNC_H
#define LMP_FIX_SPH_VESTSYNC_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHVestSync : public Fix {
 public:
  FixSPHVestSync(class LAMMPS *, int, char **);
  int setmask() override;
  void setup_pre_force(int) override;
  void pre_force(int) override {}
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
