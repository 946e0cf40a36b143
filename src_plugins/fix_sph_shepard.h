/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: periodic Shepard (zeroth-order) density
   re-initialisation for atom_style sph. Documentation: fix_sph_shepard.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/shepard,FixSPHShepard);
// clang-format on
#else

#ifndef LMP_FIX_SPH_SHEPARD_H
#define LMP_FIX_SPH_SHEPARD_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHShepard : public Fix {
 public:
  FixSPHShepard(class LAMMPS *, int, char **);
  ~FixSPHShepard() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void pre_force(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

 protected:
  int nfreq;          // re-initialise every N steps
  double cut;         // kernel support radius h [m]
  int nmax;
  double *rhonew;
  class NeighList *list;
};

}    // namespace LAMMPS_NS

#endif
#endif
