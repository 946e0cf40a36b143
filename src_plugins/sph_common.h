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

   With a background pressure pb > 0 (keyword "background pb" of the split
   styles) the pressure taken out of the pairs is not p_H but
     p_R = S(p_H - pb),  S(x) = 0 (x <= -D), (x + D)^2 / (4 D) (|x| < D),
                                x (x >= D),    D = pb / 2,
   a C1 ramp: the pairs keep the whole pressure near the surface and p_H
   deeper down (where p_H > 3 pb / 2) they keep pb, so that the water around
   a moving body is pushed onto it. The body force is then -grad p_R / rho =
   S'(p_H - pb) rho_H |g| up / rho.
------------------------------------------------------------------------- */

#ifndef LMP_SPH_COMMON_H
#define LMP_SPH_COMMON_H

#include "utils.h"

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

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
  double pb = 0.0;               // background pressure kept in the pairs [Pa] (0: the whole column removed)

  void set_background(double pb_) { pb = pb_; }
  // the split styles' arguments "zs rho0 c0 gx gy gz [background pb]" (n words); "" or what is wrong with them
  std::string read(LAMMPS *lmp, int n, char **arg)
  {
    if (n != 6 && !(n == 8 && strcmp(arg[6], "background") == 0)) return "wrong number of arguments";
    const double zs_ = utils::numeric(FLERR, arg[0], false, lmp);
    const double rho0_ = utils::numeric(FLERR, arg[1], false, lmp);
    const double c0_ = utils::numeric(FLERR, arg[2], false, lmp);
    double g[3];
    for (int k = 0; k < 3; k++) g[k] = utils::numeric(FLERR, arg[3 + k], false, lmp);
    if (rho0_ <= 0.0 || c0_ <= 0.0) return "rho0 and c0 must be > 0";
    if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) return "gravity vector must not be zero";
    set(zs_, rho0_, c0_, g);
    if (n == 8) {
      const double pb_ = utils::numeric(FLERR, arg[7], false, lmp);
      if (pb_ < 0.0) return "background pressure must be >= 0";
      set_background(pb_);
    }
    return "";
  }
  double depth(const double *x) const { return zs - (x[0] * up[0] + x[1] * up[1] + x[2] * up[2]); }
  double pressure_at_depth(double d) const { return (d > 0.0) ? B * (std::pow(1.0 + a * d, 7.0 / 6.0) - 1.0) : 0.0; }
  double pressure(const double *x) const { return pressure_at_depth(depth(x)); }
  // depth at which p_H reaches p >= 0 (the inverse of pressure_at_depth)
  double depth_of_pressure(double p) const { return (std::pow(p / B + 1.0, 6.0 / 7.0) - 1.0) / a; }
  // the pressure the split styles remove from the pairs, p_R = S(p_H - pb), and its slope S' = dp_R/dp_H
  double removed_at_depth(double d) const
  {
    const double ph = pressure_at_depth(d);
    if (pb <= 0.0) return ph;
    const double D = 0.5 * pb, x = ph - pb;
    if (x <= -D) return 0.0;
    if (x >= D) return x;
    return (x + D) * (x + D) / (4.0 * D);
  }
  double removed(const double *x) const { return removed_at_depth(depth(x)); }
  double slope_at_depth(double d) const
  {
    if (d <= 0.0) return 0.0;
    if (pb <= 0.0) return 1.0;
    const double D = 0.5 * pb, x = pressure_at_depth(d) - pb;
    if (x <= -D) return 0.0;
    if (x >= D) return 1.0;
    return (x + D) / (2.0 * D);
  }
  double slope(const double *x) const { return slope_at_depth(depth(x)); }
  // integral of S' over the part of a sphere (3D) / disc (2D) of radius r whose centre lies at depth dc,
  // i.e. the volume that feels the body force: V_sub without a background pressure
  double weighted_volume(double dc, double r, int dim) const
  {
    // vertical offset s (up) from the centre: depth dc - s; breakpoints where S' changes its form
    double brk[5] = {-r, r, dc, dc - depth_of_pressure(0.5 * pb), dc - depth_of_pressure(1.5 * pb)};
    int nb = (pb > 0.0) ? 5 : 3;
    for (int i = 0; i < nb; i++)
      for (int j = i + 1; j < nb; j++)
        if (brk[j] < brk[i]) std::swap(brk[i], brk[j]);
    static const double gx[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
    static const double gw[4] = {0.3626837833783620, 0.3137066278510819, 0.2223810344533745, 0.1012285362903763};
    double v = 0.0;
    for (int i = 0; i + 1 < nb; i++) {
      const double lo = std::fmax(brk[i], -r), hi = std::fmin(brk[i + 1], r);
      if (hi <= lo) continue;
      // s = r sin(phi): smooth integrand in phi (the chord / disc area vanishes like a square root at the poles)
      const double plo = std::asin(std::fmax(-1.0, lo / r)), phi_hi = std::asin(std::fmin(1.0, hi / r));
      const double mid = 0.5 * (plo + phi_hi), half = 0.5 * (phi_hi - plo);
      for (int k = 0; k < 8; k++) {
        const double phi = mid + half * ((k < 4) ? -gx[k] : gx[k - 4]);
        const double w = gw[k % 4] * half;
        const double c = std::cos(phi);
        const double area = (dim == 3) ? M_PI * r * r * c * c : 2.0 * r * c;
        v += w * area * r * c * slope_at_depth(dc - r * std::sin(phi));
      }
    }
    return v;
  }
  double density(const double *x) const
  {
    const double d = depth(x);
    return (d > 0.0) ? rho0 * std::pow(1.0 + a * d, 1.0 / 6.0) : rho0;
  }
};

// Lucy kernel W(r) for r < h, support h: C/h^dim (1 + 3q)(1 - q)^3, q = r/h
inline double lucy_w_r(double r, double h, int dim)
{
  const double q = r / h;
  const double u = 1.0 - q;
  const double norm = (dim == 3) ? 2.0889086280811262819e0 / (h * h * h) : 1.5915494309189533576e0 / (h * h);
  return norm * (1.0 + 3.0 * q) * u * u * u;
}

// the same from r^2
inline double lucy_w(double rsq, double h, int dim)
{
  return lucy_w_r(std::sqrt(rsq), h, dim);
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

// The sums of fix sph/shift's first pass (the kernel sum lambda_i = sum_j V_j W_ij and the concentration
// gradient sum_j V_j [1 + R (W_ij / W(ds))^4] grad_i W_ij over i in the fix's group, j in its support group),
// accumulated by pair sph/taitwater/delta in its loop ("fix sph/shift ... sums pair"): the fix owns the
// arrays (owned and ghosts, zeroed in its pre_force) and hands this over through the pair's
// extract("shift_sums"); the pair adds to them while 'active' and counts its evaluations.
struct ShiftSums {
  int active = 0;          // the arrays are ready for this step's force computation
  int nmax = 0;            // their length (atoms)
  int groupbit = 0;        // the shifted atoms (i)
  int supportbit = 0;      // the atoms that fill the kernel (j)
  double icut = 0.0;       // 1 / H
  double wnorm = 0.0;      // W(0) of the Lucy kernel of support H
  double clump = 0.0;      // R / W(ds)^4, the anti-clumping term's factor
  double *lambda = nullptr;
  double **gradc = nullptr;
  double count = 0.0;      // evaluations done by the pair
};

// One pair's terms of fix sph/shift's first pass, distance r (< H), kernel derivative wfd = dW/dr / r:
// the pair's W and its anti-clumping factor; then to i (toi) with V_j and to j (toj) with V_i.
inline void shift_pair(const ShiftSums &s, int toi, int toj, double r, double wfd, double vi, double vj,
                       double delx, double dely, double delz, double acc_i[4], double &lam_j, double *grad_j)
{
  // grouped as short chains of products (these are the loop's longest dependency: 14 in a row before)
  const double qr = r * s.icut, ur = 1.0 - qr;
  const double w = (s.wnorm * (1.0 + 3.0 * qr)) * (ur * ur * ur);    // lucy_w_r(r, H, dim)
  const double w2 = w * w;
  const double k = (1.0 + s.clump * (w2 * w2)) * wfd;                // (1 + R (W / W(ds))^4) wfd
  if (toi) {
    acc_i[0] += vj * w;
    acc_i[1] += vj * k * delx;
    acc_i[2] += vj * k * dely;
    acc_i[3] += vj * k * delz;
  }
  if (toj) {
    lam_j += vi * w;
    grad_j[0] -= vi * k * delx;
    grad_j[1] -= vi * k * dely;
    grad_j[2] -= vi * k * delz;
  }
}

}    // namespace sph_common
}    // namespace LAMMPS_NS

#endif
