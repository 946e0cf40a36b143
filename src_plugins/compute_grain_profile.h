/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: coarse-grained solid-fraction and grain-velocity profile
   along the vertical (exact slice volumes of spheres or discs), as a
   global array. Documentation: compute_grain_profile.md
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(grain/profile,ComputeGrainProfile);
// clang-format on
#else

#ifndef LMP_COMPUTE_GRAIN_PROFILE_H
#define LMP_COMPUTE_GRAIN_PROFILE_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeGrainProfile : public Compute {
 public:
  ComputeGrainProfile(class LAMMPS *, int, char **);
  ~ComputeGrainProfile() override;
  void init() override {}
  void compute_array() override;
  double memory_usage() override;

  enum { NCOL = 6, NSUM = 5 };

  // the volume (3D sphere) or area (2D disc) of radius r between the planes a < b, centre at 0
  static double slice(double r, double a, double b, int dim);

 protected:
  int axis;            // 1 = y, 2 = z: the vertical
  int nbins;
  double lo, hi, dz;
  double *sums, *sumall;
};

}    // namespace LAMMPS_NS

#endif
#endif
