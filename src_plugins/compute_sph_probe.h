/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: Shepard interpolation of SPH particles (velocity,
   density, Tait pressure) onto fixed probe points, as a global array.
   Documentation: compute_sph_probe.md
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(sph/probe,ComputeSPHProbe);
// clang-format on
#else

#ifndef LMP_COMPUTE_SPH_PROBE_H
#define LMP_COMPUTE_SPH_PROBE_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

class ComputeSPHProbe : public Compute {
 public:
  ComputeSPHProbe(class LAMMPS *, int, char **);
  ~ComputeSPHProbe() override;
  void init() override;
  void compute_array() override;
  double memory_usage() override;

  enum { NCOL = 10, NSUM = 7, NSUM_LINEAR = 31 };

 protected:
  enum { LINE, GRID, FILEPTS };
  int mode;
  int linear, nsum;             // correct linear: first-order (moving least squares) fit
  double cut, rho0, c0, B;
  double cutsq, inv_cut, wnorm;    // set in compute_array
  int npoints;
  std::vector<double> pts;     // 3 per point
  double bmin[3], bmax[3];     // bounding box of the points

  // line: x0 + k dl e, k = 0..n-1
  double lx0[3], le[3], dl;
  // grid: x0 + (i dx, j dy, k dz), x fastest
  int gn[3];
  double gx0[3], gd[3];
  // file: bins of the points (size >= cut) over their bounding box
  int nbin[3];
  double binsize[3];
  std::vector<int> binhead, binnext;

  double *sums, *sumall;       // NSUM per point

  void add_point(int p, const double *xa, double vol, const double *f);
  void visit_image(const double *xa, double vol, const double *f);
  void setup_bins();
};

}    // namespace LAMMPS_NS

#endif
#endif
