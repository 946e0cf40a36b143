/* -*- c++ -*- ----------------------------------------------------------
   lmpsed plugin: what several SPH styles share (not a style): the Lucy
   kernel of LAMMPS' SPH package, and the hydrostatic state of Tait water
   below a level surface (pair sph/split, fix sph/hydrostatic,
   fix sph/moving keyword hydro).

   With p = B [(rho/rho0)^7 - 1], B = c0^2 rho0 / 7, and dp/dd = rho g at
   depth d below the surface (d = zs - x.up, up = -g/|g|):
     p_H(d)   = B [(1 + a d)^(7/6) - 1],   a = (6/7) rho0 |g| / B
     rho_H(d) = rho0 (1 + a d)^(1/6)
   and p_H = rho_H = 0 / rho0 above the surface (d <= 0).
------------------------------------------------------------------------- */

#ifndef LMP_SPH_COMMON_H
#define LMP_SPH_COMMON_H

#include <cmath>

namespace LAMMPS_NS {
namespace sph_common {

struct Column {
  double zs = 0.0;               // surface level along up [m]
  double up[3] = {0.0, 0.0, 1.0};
  double gmag = 0.0;             // |g| [m/s^2]
  double rho0 = 0.0, B = 0.0, a = 0.0;

  void set(double zs_, double rho0_, double c0, const double g[3])
  {
    zs = zs_;
    rho0 = rho0_;
    B = c0 * c0 * rho0 / 7.0;
    gmag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int k = 0; k < 3; k++) up[k] = (gmag > 0.0) ? -g[k] / gmag : 0.0;
    a = (B > 0.0) ? 6.0 / 7.0 * rho0 * gmag / B : 0.0;
  }
  double depth(const double *x) const { return zs - (x[0] * up[0] + x[1] * up[1] + x[2] * up[2]); }
  double pressure(const double *x) const
  {
    const double d = depth(x);
    return (d > 0.0) ? B * (std::pow(1.0 + a * d, 7.0 / 6.0) - 1.0) : 0.0;
  }
  double density(const double *x) const
  {
    const double d = depth(x);
    return (d > 0.0) ? rho0 * std::pow(1.0 + a * d, 1.0 / 6.0) : rho0;
  }
};

// Lucy kernel W(r) for r^2 = rsq < h^2, support h: C/h^dim (1 + 3q)(1 - q)^3, q = r/h
inline double lucy_w(double rsq, double h, int dim)
{
  const double r = std::sqrt(rsq);
  const double q = r / h;
  const double u = 1.0 - q;
  const double norm = (dim == 3) ? 2.0889086280811262819e0 / (h * h * h) : 1.5915494309189533576e0 / (h * h);
  return norm * (1.0 + 3.0 * q) * u * u * u;
}

// Lucy kernel derivative dW/dr divided by r, support h (as LAMMPS' SPH pair styles)
inline double lucy_wfd(double r, double h, int dim)
{
  const double ih = 1.0 / h;
  const double ihsq = ih * ih;
  const double u = h - r;
  if (dim == 3) return -25.066903536973515383e0 * u * u * ihsq * ihsq * ihsq * ih;
  return -19.098593171027440292e0 * u * u * ihsq * ihsq * ihsq;
}

}    // namespace sph_common
}    // namespace LAMMPS_NS

#endif
