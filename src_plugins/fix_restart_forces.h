/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: carries the last step's per-atom forces and rates (f,
   torque, drho, desph) through a restart file, so that a run resumed
   with read_restart continues as the uninterrupted one instead of from
   forces re-evaluated at the set-up. Documentation: fix_restart_forces.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(restart/forces,FixRestartForces);
// clang-format on
#else

#ifndef LMP_FIX_RESTART_FORCES_H
#define LMP_FIX_RESTART_FORCES_H

#include "fix.h"
#include "restart_common.h"

#include <vector>

namespace LAMMPS_NS {

class FixRestartForces : public FixCarriedState {
 public:
  FixRestartForces(class LAMMPS *, int, char **);
  ~FixRestartForces() override;
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void setup(int) override;
  double compute_scalar() override;
  void *extract(const char *, int &) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;
  double memory_usage() override;

 protected:
  int has_torque, has_drho, has_desph;    // which of torque, drho, desph the atom style has
  int width;                              // values per atom: f (3) [+ torque (3)] [+ drho] [+ desph]
  int valid;                              // 1: the atoms' f etc. are the last evaluation's, in their order
  int grow_registered;
  int restored;                           // 1: the first set-up used restored values (the scalar)
  int restored_now;                       // 1 during the set-up that put them back (extract "restored_now")
  int warned;                             // the order warning was printed
  void check_order(int fatal);
  void release();
  void restore_contact_history();
  struct WallHistory {    // a granular wall's per-atom state (its pack_exchange) before the resumed set-up
    Fix *wall;
    std::vector<double> values;
    std::vector<int> offset;    // atom i's values: [offset[i], offset[i + 1])
  };
  std::vector<WallHistory> wall_history;
};

}    // namespace LAMMPS_NS

#endif
#endif
