/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: fix grain/substep - the grains' contacts sub-stepped
   inside the water's time step (impulse multiple time stepping).
   Documentation: fix_grain_substep.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(grain/substep,FixGrainSubstep);
// clang-format on
#else

#ifndef LMP_FIX_GRAIN_SUBSTEP_H
#define LMP_FIX_GRAIN_SUBSTEP_H

#include "fix.h"
#include "restart_common.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixGrainSubstep : public FixCarriedState {
 public:
  FixGrainSubstep(class LAMMPS *, int, char **);
  ~FixGrainSubstep() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_scalar() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_restart(int, double *) override;

 private:
  int nsub;                        // contact evaluations per step
  double inertia;                  // 0.4 sphere, 0.5 disc
  std::string pair_name;           // the contact pair sub-style
  int pair_named = 0;    // the pair style was named (pair STYLE): it must exist
  std::vector<std::string> wall_ids;
  class Pair *contact_pair;
  std::vector<class Fix *> walls;
  double dtfull, dtsub;
  int nmax_fast, nmax_work;
  double **ffast;                  // per owned atom: contact force (0-2) and torque (3-5) at its x
  double **fwork, **twork;         // scratch f, torque of owned + ghost atoms during an evaluation
  double **fwall, **twall;         // the walls' part of the set-up's evaluation (owned)
  int valid, grow_registered;

  void set_contact_dt(double);
  void evaluate_contacts(bool walls_apart = false);
  void grow_fast();
  void kick(double dt_slow, double dt_fast);
};

}    // namespace LAMMPS_NS

#endif
#endif
