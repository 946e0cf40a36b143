/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: XSPH velocity correction (Monaghan 1989; Vetsch 2012,
   eq 4.32) for particles integrated by fix sph.
   Documentation: fix_sph_xsph.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/xsph,FixSPHXSPH);
// clang-format on
#else

#ifndef LMP_FIX_SPH_XSPH_H
#define LMP_FIX_SPH_XSPH_H

#include "fix.h"
#include "restart_common.h"

namespace LAMMPS_NS {

class FixSPHXSPH : public FixCarriedState {
 public:
  FixSPHXSPH(class LAMMPS *, int, char **);
  ~FixSPHXSPH() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void reset_dt() override;
  double compute_vector(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  // restart: Delta u of the last step (per atom), used instead of a new evaluation at the first set-up
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;

 protected:
  double epsilon;     // epsilon_X [-]
  double cut;         // kernel support radius h [m]
  double dtv;
  int nmax;
  double **dv;        // XSPH correction Delta u of owned atoms [m/s]
  int ready;          // dv holds the correction for the current owned atoms
  class NeighList *list;
  int valid;          // restart: dv belongs to the owned atoms in their order (no init() since the last evaluation)
  int grow_registered;
  void use_saved();
};

}    // namespace LAMMPS_NS

#endif
#endif
