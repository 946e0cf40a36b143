/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: outlet sink of weakly compressible SPH (open outflow
   boundary): atoms of the group that enter a region are deleted, with
   atom->natoms kept exact so that LAMMPS' lost-atom check still catches
   atoms lost anywhere else. Documentation: fix_sph_outflow.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/outflow,FixSPHOutflow);
// clang-format on
#else

#ifndef LMP_FIX_SPH_OUTFLOW_H
#define LMP_FIX_SPH_OUTFLOW_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHOutflow : public Fix {
 public:
  FixSPHOutflow(class LAMMPS *, int, char **);
  ~FixSPHOutflow() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void pre_exchange() override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  char *idregion;
  class Region *region;
  int pending;                   // all ranks: delete at the next pre_exchange (forced reneighbor)
  double ndeleted, mdeleted;     // cumulative count and mass (per-type mass) deleted
  int any_inside();
};

}    // namespace LAMMPS_NS

#endif
#endif
