/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: inlet buffer of weakly compressible SPH (open inflow
   boundary): the buffer atoms move rigidly with a prescribed velocity,
   an atom that crosses the inlet plane becomes fluid and is replaced by
   a new buffer atom one buffer length upstream.
   Documentation: fix_sph_inflow.md
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/inflow,FixSPHInflow);
// clang-format on
#else

#ifndef LMP_FIX_SPH_INFLOW_H
#define LMP_FIX_SPH_INFLOW_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixSPHInflow : public Fix {
 public:
  FixSPHInflow(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void pre_exchange() override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  int fluid_type;                 // Tf
  int axis;                       // 0, 1, 2
  double plane;                   // X0
  double length;                  // L
  double uvec[3];                 // (ux, uy, uz)
  int pcoord;                     // profile coordinate, -1: uniform
  std::vector<double> pc, ps;     // profile nodes (c_k, s_k), c increasing
  int releasebits;                // group bits given to a released atom
  int crossed;                    // an owned buffer atom has x_axis >= X0 (since the last release)
  int pending;                    // all ranks: release at the next pre_exchange (forced reneighbor)
  double nreleased, mreleased;    // cumulative count and mass (per-type mass of Tf) released

  void velocity_at(const double *x, double *u) const;
  int check_crossed();
};

}    // namespace LAMMPS_NS

#endif
#endif
