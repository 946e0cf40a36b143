/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: drives a periodic flume at a prescribed bulk velocity
   with a uniform body acceleration a(t) along one axis, set every step by
   a PI controller with one time constant T. Documentation: fix_flow_drive.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(flow/drive,FixFlowDrive);
// clang-format on
#else

#ifndef LMP_FIX_FLOW_DRIVE_H
#define LMP_FIX_FLOW_DRIVE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixFlowDrive : public Fix {
 public:
  FixFlowDrive(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  int axis;            // 0, 1, 2 = x, y, z
  double target;       // U, the prescribed bulk velocity
  double tau;          // T, the controller's time constant
  double accel;        // a, the body acceleration applied in the last evaluation
  double integral;     // I, the controller's integral term (starts at a0)
  double ubulk;        // U_b, the group's bulk velocity measured at the last evaluation
  double mass_total;   // sum of the group's masses at the last evaluation
  int restored;        // 1: a, I, U_b came from a restart file and the first set-up has not used them yet

  void measure();
  void apply();
};

}    // namespace LAMMPS_NS

#endif
#endif
