/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/dem/drag

   Unresolved (mesoscale) two-way SPH-DEM coupling for grains smaller
   than or similar to the SPH particles (Robinson, Ramaioli & Luding
   2014, Int. J. Multiphase Flow 59; the usual CFD-DEM force set).
   For each grain i (radius r_i, velocity v_i), over the SPH fluid atoms
   j within the kernel support H (Lucy kernel W, as LAMMPS' SPH package):

     w_j    = V_j W(r_ij),  V_j = m_type(j) / rho_j,  S_i = sum_j w_j
     u_f    = sum_j w_j v_j / S_i                     (Shepard velocity)
     pbar   = sum_j w_j p_j / S_i,  p_j = B [(rho_j/rho0)^7 - 1]
     grad p = sum_j V_j (p_j - pbar) grad_i W_ij
     F_i    = min(S_i, 1) [ -V_i grad p + 1/2 rho0 C_D A_i |u_r| u_r ]
              u_r = u_f - v_i,  C_D = (0.63 + 4.8/sqrt(Re))^2 (Dallavalle),
              Re = 2 r_i |u_r| / nu
     fluid j gets -F_i w_j / S_i   (sum over j: -F_i, momentum conserved)

   With "pair_style sph/dem/drag gradient corrected" grad p is multiplied
   by M^-1, M = sum_j V_j (x_j - x_i) (x) grad_i W_ij (exact for a linear
   pressure field; the plain sum is 1e-2 off on a lattice with H = 3 ds).

   V_i = 4/3 pi r^3, A_i = pi r^2 (3D); V_i = pi r^2, A_i = 2 r (2D, per
   unit depth). Grains are the atoms with radius > 0, fluid atoms those
   with radius 0 (atom_style hybrid sphere sph, SPH particles as points).

   With "lift C_L" the shear lift of Wiberg & Smith (1985) is added,
   F_L = 2 rho0 C_L A r (t - (t.e) e), t = G^T u_r, e = u_r/|u_r|, G the
   water's (corrected) velocity gradient at the grain: in a shear flow
   0.5 rho0 C_L A (u_top^2 - u_bottom^2).

   With "layer DZ [axis A]" the water's velocity in the drag and the lift is
   the profile of the whole domain's water along A (default y in 2D, z in
   3D: across the bed), in bins of DZ, at the grain's height (linear between
   bin centres): u_f(z) = sum_{j in bin} V_j v_j / sum_{j in bin} V_j, the
   horizontally averaged velocity that DEM-RANS bed-load models give their
   grains (Duran, Andreotti & Claudin 2012; Maurin et al. 2015), instead of
   the kernel's local average, which holds the water that the grain's own
   drag reaction slows. For flows homogeneous along the bed (a periodic
   flume) only; the reaction stays local (momentum is conserved).

   With "fluctuations U YB H SEED" the water's velocity at each grain gets a
   random near-bed turbulent fluctuation (the mixing-length water has none):
   amplitudes of Nezu & Nakagawa (1993) from the friction velocity U and
   the height above the bed level YB (depth H), the streamwise and
   bed-normal parts correlated by the shear stress, time scale kappa d / U
   (the eddy turnover of the log layer one grain diameter d above the bed),
   a stateless sum of random modes per grain (the same on any number of
   ranks and across restarts); the water takes the opposite of the drag.
   "time_factor F" multiplies that time scale, "decay_factor F" the decay
   length d of the amplitudes into the bed (both 1 by default).

   With "hindrance difelice" the drag is multiplied by eps^-chi (Di Felice
   1994, Int. J. Multiphase Flow 20, eq. 9 and 13), eps = 1 - phi the fluid
   fraction at the grain: pass 0 gives each fluid atom the solid fraction
   phi_j = sum_g V_g W(r_gj) of the grains around it, the grain takes its
   Shepard average phi = sum_j w_j phi_j / S_i (in 2D the disc area fraction
   is mapped to the 3D-equivalent eps = 1 - 2/sqrt(pi sqrt 3) phi^1.5).

   Two passes over the neighbour list: pass 1 sums the kernel sums of each
   grain (ghost grains' sums reverse-communicated to their owners with
   newton on), the owner computes F_i and the reaction per unit weight
   F_i / S_i, which is forward-communicated to the ghost grains; pass 2
   gives the reaction to the fluid atoms (ghosts too with newton on, whose
   forces LAMMPS reverse-communicates).
------------------------------------------------------------------------- */

#include "pair_sph_dem_drag.h"
#include "sph_common.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using sph_common::lucy_w_r;
using sph_common::lucy_wfd;

/* ---------------------------------------------------------------------- */

PairSPHDEMDrag::PairSPHDEMDrag(LAMMPS *lmp) : Pair(lmp)
{
  restartinfo = 0;
  writedata = 0;
  single_enable = 1;    // single() returns 0 (no pairwise form): compute group/group sees nothing of it
  corrected = 0;
  react_all = 0;
  hindrance = 0;
  lift = 0.0;
  layer = 0.0;
  layer_axis = -1;
  fl_ustar = fl_bed = fl_depth = 0.0;
  fl_seed = 0;
  comm_what = COMM_SUMS;
  phif = nullptr;
  cut = rho0 = csound = visc = bcoef = nullptr;
  nmax = 0;
  sums = react = fwater = fluct = nullptr;
  exposure = 0;
  exposure_plane = 0.0;
  comm_forward = 6;
  comm_reverse = NSUM;
}

/* ---------------------------------------------------------------------- */

PairSPHDEMDrag::~PairSPHDEMDrag()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(rho0);
    memory->destroy(csound);
    memory->destroy(visc);
    memory->destroy(bcoef);
  }
  memory->destroy(sums);
  memory->destroy(react);
  memory->destroy(phif);
  memory->destroy(fwater);
  memory->destroy(fluct);
}

/* ---------------------------------------------------------------------- */

void PairSPHDEMDrag::grow_work()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(sums);
    memory->destroy(react);
    memory->create(sums, nmax, NSUM, "pair:sph/dem/drag:sums");
    memory->create(react, nmax, 6, "pair:sph/dem/drag:react");
    memory->destroy(phif);
    memory->create(phif, nmax, "pair:sph/dem/drag:phif");
    memory->destroy(fwater);
    memory->create(fwater, nmax, 3, "pair:sph/dem/drag:fwater");
    memory->destroy(fluct);
    memory->create(fluct, nmax, 3, "pair:sph/dem/drag:fluct");
  }
}

/* ---------------------------------------------------------------------- */

double PairSPHDEMDrag::cd_times_speed(double speed, double radius, double nu)
{
  const double a = 0.63 * sqrt(speed) + 4.8 * sqrt(nu / (2.0 * radius));
  return a * a;
}

double PairSPHDEMDrag::difelice_factor(double eps, double speed, double radius, double nu)
{
  if (eps < EPS_MIN) eps = EPS_MIN;
  if (eps >= 1.0) return 1.0;
  const double re = (nu > 0.0) ? 2.0 * radius * speed / nu : 1.0e12;
  const double lg = (re > 1.0e-12) ? log10(re) : -12.0;
  const double chi = 3.7 - 0.65 * exp(-0.5 * (1.5 - lg) * (1.5 - lg));
  return pow(eps, -chi);
}

/* ----------------------------------------------------------------------
   keyword exposure: the fraction of a grain's frontal area (3D: its
   cross-section disc; 2D: its diameter) above the zero plane, for a centre
   y above the plane (y < -r: buried, 0; y > r: 1)
------------------------------------------------------------------------- */

double PairSPHDEMDrag::exposed_fraction(double y, double r, int dim)
{
  const double c = (y >= r) ? 1.0 : ((y <= -r) ? -1.0 : y / r);
  if (dim == 2) return 0.5 * (1.0 + c);
  return 0.5 + (c * sqrt(1.0 - c * c) + asin(c)) / M_PI;
}

double PairSPHDEMDrag::eps_of_disc_fraction(double phi)
{
  if (phi <= 0.0) return 1.0;
  return 1.0 - 2.0 / sqrt(M_PI * sqrt(3.0)) * phi * sqrt(phi);
}

/* ----------------------------------------------------------------------
   keyword "gradient corrected": g <- M^-1 g with M = sum_j V_j (x_j - x_i) (x)
   grad_i W_ij (symmetric), which makes the gradient of a linear pressure field
   exact up to the Shepard residual (p_i - pbar) sum_j V_j grad_i W_ij; the
   plain gradient is kept where det M is below DETMIN (few, one-sided neighbours)
------------------------------------------------------------------------- */

void PairSPHDEMDrag::renormalise(const double *s, int dim, double &gx, double &gy, double &gz)
{
  constexpr double DETMIN2 = 1.0e-2, DETMIN3 = 1.0e-3;
  const double a = s[MXX], b = s[MYY], c = s[MZZ], d = s[MXY], e = s[MXZ], f = s[MYZ];
  if (dim == 2) {
    const double det = a * b - d * d;
    if (det < DETMIN2) return;
    const double x = (b * gx - d * gy) / det, y = (a * gy - d * gx) / det;
    gx = x;
    gy = y;
    return;
  }
  // cofactors of the symmetric matrix [[a d e] [d b f] [e f c]]
  const double c00 = b * c - f * f, c01 = e * f - d * c, c02 = d * f - b * e;
  const double c11 = a * c - e * e, c12 = d * e - a * f, c22 = a * b - d * d;
  const double det = a * c00 + d * c01 + e * c02;
  if (det < DETMIN3) return;
  const double x = (c00 * gx + c01 * gy + c02 * gz) / det;
  const double y = (c01 * gx + c11 * gy + c12 * gz) / det;
  const double z = (c02 * gx + c12 * gy + c22 * gz) / det;
  gx = x;
  gy = y;
  gz = z;
}

/* ---------------------------------------------------------------------- */

int PairSPHDEMDrag::grain_first(int a, int b) const
{
  const double ra = atom->radius[a], rb = atom->radius[b];
  if (ra > 0.0 && rb > 0.0)
    error->one(FLERR,
               "Pair sph/dem/drag: atoms {} and {} (types {} and {}) both have a radius > 0; the style pairs "
               "SPH fluid atoms (radius 0: set diameter 0) with grains (radius > 0)",
               atom->tag[a], atom->tag[b], atom->type[a], atom->type[b]);
  if (ra > 0.0) return 1;
  if (rb > 0.0) return 0;
  return -1;
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   fn(g, fl, itype, jtype, rsq, del) for every grain-fluid pair of the
   neighbour list within the support (del = x_g - x_fl); with newton off
   only where the atom `owner` names (the grain or the fluid atom) is owned:
   the processor owning the other atom has the pair too
------------------------------------------------------------------------- */

template <class F> void PairSPHDEMDrag::each_pair(int owner, F &&fn)
{
  double **x = atom->x;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cutsq[itype][jtype]) continue;
      const int first = grain_first(i, j);
      if (first < 0) continue;
      const int g = first ? i : j, fl = first ? j : i;
      if (!(newton_pair || (owner == GRAIN_OWNS ? g : fl) < nlocal)) continue;
      const double sgn = first ? 1.0 : -1.0;
      const double del[3] = {sgn * dx, sgn * dy, sgn * dz};
      fn(g, fl, itype, jtype, rsq, del);
    }
  }
}

/* ----------------------------------------------------------------------
   keyword layer: the water's velocity profile along `axis` over the whole
   domain, bins of width `layer` from boxlo; owned fluid atoms only, summed
   over the ranks
------------------------------------------------------------------------- */

void PairSPHDEMDrag::layer_profile(int axis)
{
  const double lo = domain->boxlo[axis];
  const int nbins = static_cast<int>(ceil((domain->boxhi[axis] - lo) / layer));
  std::vector<double> mine(4 * nbins, 0.0);
  double **x = atom->x, **v = atom->v;
  const double *radius = atom->radius, *rho = atom->rho, *mass = atom->mass;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) {
    if (radius[i] > 0.0 || !fluid_type[type[i]] || rho[i] <= 0.0) continue;
    int b = static_cast<int>(floor((x[i][axis] - lo) / layer));
    b = (b < 0) ? 0 : (b >= nbins ? nbins - 1 : b);
    const double vol = mass[type[i]] / rho[i];
    mine[4 * b] += vol;
    mine[4 * b + 1] += vol * v[i][0];
    mine[4 * b + 2] += vol * v[i][1];
    mine[4 * b + 3] += vol * v[i][2];
  }
  profile.assign(4 * nbins, 0.0);
  MPI_Allreduce(mine.data(), profile.data(), 4 * nbins, MPI_DOUBLE, MPI_SUM, world);
}

int PairSPHDEMDrag::layer_velocity(double z, int axis, double *u) const
{
  const int nbins = static_cast<int>(profile.size() / 4);
  const double p = (z - domain->boxlo[axis]) / layer - 0.5;    // in bin-centre units
  int b0 = static_cast<int>(floor(p));
  const double f = p - b0;
  int b1 = b0 + 1;
  b0 = (b0 < 0) ? 0 : (b0 >= nbins ? nbins - 1 : b0);
  b1 = (b1 < 0) ? 0 : (b1 >= nbins ? nbins - 1 : b1);
  const double vol0 = profile[4 * b0], vol1 = profile[4 * b1];
  const double w0 = (vol0 > 0.0) ? (1.0 - f) / vol0 : 0.0, w1 = (vol1 > 0.0) ? f / vol1 : 0.0;  // per summed volume
  const double norm = w0 * vol0 + w1 * vol1;
  if (norm <= 0.0) return 0;
  for (int a = 0; a < 3; a++) u[a] = (w0 * profile[4 * b0 + 1 + a] + w1 * profile[4 * b1 + 1 + a]) / norm;
  return 1;
}

/* ---------------------------------------------------------------------- */

void PairSPHDEMDrag::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  grow_work();

  double **v = atom->v;
  double **f = atom->f;
  double *rho = atom->rho;
  double *radius = atom->radius;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  for (int i = 0; i < nall; i++) {
    for (int k = 0; k < NSUM; k++) sums[i][k] = 0.0;
    for (int k = 0; k < 6; k++) react[i][k] = 0.0;
  }
  for (int i = 0; i < nlocal; i++) {
    fwater[i][0] = fwater[i][1] = fwater[i][2] = 0.0;
    fluct[i][0] = fluct[i][1] = fluct[i][2] = 0.0;
  }
  const int axis = (layer_axis >= 0) ? layer_axis : dim - 1;
  if (layer > 0.0) layer_profile(axis);
  const double now = update->atime + (update->ntimestep - update->atimestep) * update->dt;

  // pass 0 (hindrance): the solid fraction at every fluid atom, sum over its grains of V_g W

  if (hindrance) {
    for (int i = 0; i < nall; i++) phif[i] = 0.0;
    each_pair(FLUID_OWNS, [&](int g, int fl, int itype, int jtype, double rsq, const double *) {
      const double rg = radius[g];
      const double vg = (dim == 3) ? 4.0 / 3.0 * M_PI * rg * rg * rg : M_PI * rg * rg;
      phif[fl] += vg * lucy_w_r(sqrt(rsq), cut[itype][jtype], dim);
    });
    comm_what = COMM_PHI;
    if (newton_pair) comm->reverse_comm(this);
    comm->forward_comm(this);
  }

  // pass 1: kernel sums of every grain over its fluid neighbours

  each_pair(GRAIN_OWNS, [&](int g, int fl, int itype, int jtype, double rsq, const double *del) {
    const double delx = del[0], dely = del[1], delz = del[2];    // x_g - x_fl
    const double r = sqrt(rsq);
    const double h = cut[itype][jtype];
    const double vol = mass[type[fl]] / rho[fl];
    const double w = vol * lucy_w_r(r, h, dim);
    const double vwfd = vol * lucy_wfd(r, h, dim);    // V_j dW/dr / r: V_j grad_g W = vwfd del
    const double r0 = rho0[itype][jtype];
    const double q = rho[fl] / r0, q3 = q * q * q;
    const double p = bcoef[itype][jtype] * (q3 * q3 * q - 1.0);

    double *s = sums[g];
    s[S] += w;
    s[SVX] += w * v[fl][0];
    s[SVY] += w * v[fl][1];
    s[SVZ] += w * v[fl][2];
    s[SP] += w * p;
    s[GPX] += p * vwfd * delx;
    s[GPY] += p * vwfd * dely;
    s[GPZ] += p * vwfd * delz;
    s[G0X] += vwfd * delx;
    s[G0Y] += vwfd * dely;
    s[G0Z] += vwfd * delz;
    s[SRHO] += w * r0;
    s[SNU] += w * visc[itype][jtype];
    if (hindrance) s[SPHI] += w * phif[fl];
    if (exposure && atom->x[fl][axis] > exposure_plane) {
      s[SA] += w;
      s[SAVX] += w * v[fl][0];
      s[SAVY] += w * v[fl][1];
      s[SAVZ] += w * v[fl][2];
    }
    if (lift > 0.0) {
      for (int a = 0; a < 3; a++) {
        const double va = v[fl][a] * vwfd;
        s[GVXX + 3 * a] += va * delx;
        s[GVXX + 3 * a + 1] += va * dely;
        s[GVXX + 3 * a + 2] += va * delz;
      }
    }
    // M = sum_j V_j (x_j - x_g) (x) grad_g W = -sum_j V_j wfd del (x) del (~ identity in the bulk)
    s[MXX] -= vwfd * delx * delx;
    s[MYY] -= vwfd * dely * dely;
    s[MZZ] -= vwfd * delz * delz;
    s[MXY] -= vwfd * delx * dely;
    s[MXZ] -= vwfd * delx * delz;
    s[MYZ] -= vwfd * dely * delz;
  });
  comm_what = COMM_SUMS;
  if (newton_pair) comm->reverse_comm(this);

  // the force on each owned grain, and its reaction per unit weight

  for (int i = 0; i < nlocal; i++) {
    const double *s = sums[i];
    if (radius[i] <= 0.0 || s[S] < SMIN) continue;
    const double ri = radius[i];
    const double sinv = 1.0 / s[S];
    const double pbar = s[SP] * sinv;
    double gpx = s[GPX] - pbar * s[G0X];
    double gpy = s[GPY] - pbar * s[G0Y];
    double gpz = s[GPZ] - pbar * s[G0Z];
    if (corrected) renormalise(s, dim, gpx, gpy, gpz);
    const double rho0e = s[SRHO] * sinv, nue = s[SNU] * sinv;
    // the water's velocity at the grain: the kernel's Shepard average, or the profile's at its height (layer)
    double uf[3] = {s[SVX] * sinv, s[SVY] * sinv, s[SVZ] * sinv};
    if (layer > 0.0) layer_velocity(atom->x[i][axis], axis, uf);
    if (fl_ustar > 0.0) {
      // the turbulent fluctuation at the grain, along x, the lateral axis and the bed-normal axis
      double du[3];
      fluctuation(fl_seed, atom->tag[i], now, atom->x[i][axis] - fl_bed, ri, fl_ustar, fl_depth, fl_time, fl_decay,
                  dim, du);
      const int lateral = 3 - axis;     // axis is y or z (checked): the lateral one is the other of y, z
      fluct[i][0] = du[0];
      fluct[i][axis] = du[2];
      if (dim == 3) fluct[i][lateral] = du[1];
      for (int a = 0; a < 3; a++) uf[a] += fluct[i][a];
    }
    const double urx = uf[0] - v[i][0];
    const double ury = uf[1] - v[i][1];
    const double urz = uf[2] - v[i][2];
    const double speed = sqrt(urx * urx + ury * ury + urz * urz);
    const double vi = (dim == 3) ? 4.0 / 3.0 * M_PI * ri * ri * ri : M_PI * ri * ri;
    const double ai = (dim == 3) ? M_PI * ri * ri : 2.0 * ri;
    // the drag coefficient of the kernel's water (with exposure the drag is split instead: exposure_force)
    double cdrag = exposure ? 0.0 : drag_factor * 0.5 * rho0e * ai * cd_times_speed(speed, ri, nue);
    if (hindrance && !exposure) {
      const double phi = s[SPHI] * sinv;
      const double eps = (dim == 3) ? 1.0 - phi : eps_of_disc_fraction(phi);
      cdrag *= difelice_factor(eps, speed, ri, nue);
    }
    const double frac = (s[S] < 1.0) ? s[S] : 1.0;
    double flx = 0.0, fly = 0.0, flz = 0.0;
    if (lift > 0.0 && speed > 0.0) {
      // the fluid's velocity gradient G_ab = dv_a/dx_b at the grain (corrected as the pressure gradient), then
      // the shear lift 0.5 rho C_L A (|u_r(x + r n)|^2 - |u_r(x - r n)|^2) = 2 rho C_L A r n . G^T u_r over the
      // directions n normal to u_r: F_L = 2 rho C_L A r (t - (t . e) e), t = G^T u_r, e = u_r / |u_r|
      const double ubar[3] = {s[SVX] * sinv, s[SVY] * sinv, s[SVZ] * sinv};
      const double ur[3] = {urx, ury, urz};
      double t[3] = {0.0, 0.0, 0.0};
      for (int a = 0; a < 3; a++) {
        double gx = s[GVXX + 3 * a] - ubar[a] * s[G0X];
        double gy = s[GVXX + 3 * a + 1] - ubar[a] * s[G0Y];
        double gz = s[GVXX + 3 * a + 2] - ubar[a] * s[G0Z];
        if (corrected) renormalise(s, dim, gx, gy, gz);
        t[0] += ur[a] * gx;
        t[1] += ur[a] * gy;
        t[2] += ur[a] * gz;
      }
      const double te = (t[0] * urx + t[1] * ury + t[2] * urz) / (speed * speed);
      const double cl = 2.0 * rho0e * lift * ai * ri;
      flx = cl * (t[0] - te * urx);
      fly = cl * (t[1] - te * ury);
      flz = (dim == 3) ? cl * (t[2] - te * urz) : 0.0;
    }
    if (exposure) {
      const double fl3[3] = {flx, fly, flz}, gp3[3] = {gpx, gpy, gpz};
      exposure_force(i, s, frac, vi, ai, rho0e, nue, fl3, gp3, dim, axis);
      continue;
    }
    const double fx = frac * (-vi * gpx + cdrag * urx + flx);
    const double fy = frac * (-vi * gpy + cdrag * ury + fly);
    const double fz = frac * (-vi * gpz + cdrag * urz + flz);
    f[i][0] += fx;
    f[i][1] += fy;
    f[i][2] += fz;
    fwater[i][0] = fx;
    fwater[i][1] = fy;
    fwater[i][2] = fz;
    // the water's share: the drag alone (reaction drag, the default) or the whole force (reaction all)
    const double keep = react_all ? 0.0 : 1.0;
    react[i][0] = (fx + keep * frac * vi * gpx) * sinv;
    react[i][1] = (fy + keep * frac * vi * gpy) * sinv;
    react[i][2] = (fz + keep * frac * vi * gpz) * sinv;
  }
  comm_what = COMM_REACT;
  comm->forward_comm(this);

  // pass 2: the reaction -F_g w_j / S_g on the fluid atoms

  double **x = atom->x;
  each_pair(FLUID_OWNS, [&](int g, int fl, int itype, int jtype, double rsq, const double *) {
    const double *rg = (exposure && x[fl][axis] <= exposure_plane) ? react[g] + 3 : react[g];
    if (rg[0] == 0.0 && rg[1] == 0.0 && rg[2] == 0.0) return;
    const double w = mass[type[fl]] / rho[fl] * lucy_w_r(sqrt(rsq), cut[itype][jtype], dim);
    f[fl][0] -= rg[0] * w;
    f[fl][1] -= rg[1] * w;
    f[fl][2] -= rg[2] * w;
  });

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   keyword exposure: grain i's drag in two parts at the zero plane. The
   exposed fraction e of its frontal area takes the single grain's drag in
   the water above the plane (the kernel's fluid atoms above it), the rest
   the (hindered) drag in the water below; each part's reaction goes to the
   fluid atoms whose velocity it used (a side without water: the other's)
------------------------------------------------------------------------- */

void PairSPHDEMDrag::exposure_force(int i, const double *s, double frac, double vi, double ai, double rho0e,
                                    double nue, const double *flift, const double *gp, int dim, int axis)
{
  double **v = atom->v, **f = atom->f;
  const double ri = atom->radius[i];
  const double e = exposed_fraction(atom->x[i][axis] - exposure_plane, ri, dim);
  const double sa = s[SA], sb = s[S] - s[SA];
  // a side counts with more than SMIN of the kernel sum; the larger side always (S >= SMIN: its sum is > 0)
  const int has_a = sa > SMIN || sa >= sb, has_b = sb > SMIN || sb > sa;
  double ua[3], ub[3];
  for (int a = 0; a < 3; a++) {
    const double above = has_a ? s[SAVX + a] / sa : 0.0;
    const double below = has_b ? (s[SVX + a] - s[SAVX + a]) / sb : 0.0;
    ua[a] = (has_a ? above : below) + fluct[i][a];
    ub[a] = (has_b ? below : above) + fluct[i][a];
  }
  double ura[3], urb[3];
  for (int a = 0; a < 3; a++) {
    ura[a] = ua[a] - v[i][a];
    urb[a] = ub[a] - v[i][a];
  }
  const double speed_a = sqrt(ura[0] * ura[0] + ura[1] * ura[1] + ura[2] * ura[2]);
  const double speed_b = sqrt(urb[0] * urb[0] + urb[1] * urb[1] + urb[2] * urb[2]);
  const double ca = e * drag_factor * 0.5 * rho0e * ai * cd_times_speed(speed_a, ri, nue);
  double cb = (1.0 - e) * drag_factor * 0.5 * rho0e * ai * cd_times_speed(speed_b, ri, nue);
  if (hindrance) {
    const double phi = s[SPHI] / s[S];
    const double eps = (dim == 3) ? 1.0 - phi : eps_of_disc_fraction(phi);
    cb *= difelice_factor(eps, speed_b, ri, nue);
  }
  // the shares per unit weight: the lift (and with reaction all the pressure-gradient force) over all fluid
  // atoms, each drag part over its side's
  const double keep = react_all ? 0.0 : 1.0;
  const double to_above_a = has_a ? 1.0 / sa : 0.0, to_below_a = has_a ? 0.0 : 1.0 / sb;
  const double to_below_b = has_b ? 1.0 / sb : 0.0, to_above_b = has_b ? 0.0 : 1.0 / sa;
  for (int a = 0; a < 3; a++) {
    const double da = ca * ura[a], db = cb * urb[a];
    const double fa = frac * (-vi * gp[a] + da + db + flift[a]);
    f[i][a] += fa;
    fwater[i][a] = fa;
    const double common = frac * (flift[a] - (1.0 - keep) * vi * gp[a]) / s[S];
    react[i][a] = common + frac * (da * to_above_a + db * to_above_b);
    react[i][3 + a] = common + frac * (da * to_below_a + db * to_below_b);
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHDEMDrag::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(rho0, n + 1, n + 1, "pair:rho0");
  memory->create(csound, n + 1, n + 1, "pair:csound");
  memory->create(visc, n + 1, n + 1, "pair:visc");
  memory->create(bcoef, n + 1, n + 1, "pair:bcoef");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) cut[i][j] = rho0[i][j] = csound[i][j] = visc[i][j] = bcoef[i][j] = 0.0;
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   pair_style sph/dem/drag [gradient plain | corrected] [reaction drag | all]
------------------------------------------------------------------------- */

void PairSPHDEMDrag::settings(int narg, char **arg)
{
  corrected = 0;
  react_all = 0;
  hindrance = 0;
  lift = 0.0;
  layer = 0.0;
  layer_axis = -1;
  fl_ustar = fl_bed = fl_depth = 0.0;
  fl_seed = 0;
  fl_time = fl_decay = 1.0;
  drag_factor = 1.0;
  exposure = 0;
  exposure_plane = 0.0;
  const char *use = "Illegal pair_style sph/dem/drag command: pair_style sph/dem/drag [gradient plain|corrected] "
                    "[reaction drag|all] [hindrance none|difelice] [lift C_L] [layer DZ] [axis x|y|z] "
                    "[fluctuations U YB H SEED] [time_factor F] [decay_factor F] [drag_factor F] [exposure ZP]";
  for (int a = 0; a < narg; a += 2) {
    if (strcmp(arg[a], "fluctuations") == 0) {
      if (a + 4 >= narg) error->all(FLERR, use);
      fl_ustar = utils::numeric(FLERR, arg[a + 1], false, lmp);
      fl_bed = utils::numeric(FLERR, arg[a + 2], false, lmp);
      fl_depth = utils::numeric(FLERR, arg[a + 3], false, lmp);
      fl_seed = utils::bnumeric(FLERR, arg[a + 4], false, lmp);
      if (fl_ustar <= 0.0) error->all(FLERR, "Pair sph/dem/drag: fluctuations U = {} must be > 0 (m/s)", fl_ustar);
      if (fl_depth <= 0.0) error->all(FLERR, "Pair sph/dem/drag: fluctuations H = {} must be > 0 (m)", fl_depth);
      a += 3;
      continue;
    }
    if (a + 1 >= narg) error->all(FLERR, use);
    if (strcmp(arg[a], "gradient") == 0 && strcmp(arg[a + 1], "plain") == 0)
      corrected = 0;
    else if (strcmp(arg[a], "gradient") == 0 && strcmp(arg[a + 1], "corrected") == 0)
      corrected = 1;
    else if (strcmp(arg[a], "reaction") == 0 && strcmp(arg[a + 1], "drag") == 0)
      react_all = 0;
    else if (strcmp(arg[a], "reaction") == 0 && strcmp(arg[a + 1], "all") == 0)
      react_all = 1;
    else if (strcmp(arg[a], "hindrance") == 0 && strcmp(arg[a + 1], "none") == 0)
      hindrance = 0;
    else if (strcmp(arg[a], "hindrance") == 0 && strcmp(arg[a + 1], "difelice") == 0)
      hindrance = 1;
    else if (strcmp(arg[a], "lift") == 0) {
      lift = utils::numeric(FLERR, arg[a + 1], false, lmp);
      if (lift < 0.0) error->all(FLERR, "Pair sph/dem/drag: lift C_L = {} must be >= 0", lift);
    } else if (strcmp(arg[a], "layer") == 0) {
      layer = utils::numeric(FLERR, arg[a + 1], false, lmp);
      if (layer <= 0.0) error->all(FLERR, "Pair sph/dem/drag: layer DZ = {} must be > 0 (m)", layer);
    } else if (strcmp(arg[a], "axis") == 0 && strlen(arg[a + 1]) == 1 && arg[a + 1][0] >= 'x' &&
               arg[a + 1][0] <= 'z')
      layer_axis = arg[a + 1][0] - 'x';
    else if (strcmp(arg[a], "time_factor") == 0) {
      fl_time = utils::numeric(FLERR, arg[a + 1], false, lmp);
      if (fl_time <= 0.0 || fl_time > 100.0)
        error->all(FLERR, "Pair sph/dem/drag: time_factor = {} must be in (0, 100]", fl_time);
    } else if (strcmp(arg[a], "decay_factor") == 0) {
      fl_decay = utils::numeric(FLERR, arg[a + 1], false, lmp);
      if (fl_decay <= 0.0 || fl_decay > 100.0)
        error->all(FLERR, "Pair sph/dem/drag: decay_factor = {} must be in (0, 100]", fl_decay);
    } else if (strcmp(arg[a], "drag_factor") == 0) {
      drag_factor = utils::numeric(FLERR, arg[a + 1], false, lmp);
      if (drag_factor <= 0.0 || drag_factor > 10.0)
        error->all(FLERR, "Pair sph/dem/drag: drag_factor = {} must be in (0, 10]", drag_factor);
    } else if (strcmp(arg[a], "exposure") == 0) {
      exposure = 1;
      exposure_plane = utils::numeric(FLERR, arg[a + 1], false, lmp);
    } else
      error->all(FLERR, use);
  }
  if (exposure && layer > 0.0)
    error->all(FLERR, "Pair sph/dem/drag: exposure and layer both set the drag's water velocity: give one of them");
}

/* ----------------------------------------------------------------------
   pair_coeff I J H rho0 c0 nu   (I, J: fluid and grain types, either order)
------------------------------------------------------------------------- */

void PairSPHDEMDrag::coeff(int narg, char **arg)
{
  if (narg != 6) error->all(FLERR, "Incorrect args for pair_coeff sph/dem/drag: I J H rho0 c0 nu");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double h_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double rho0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double nu_one = utils::numeric(FLERR, arg[5], false, lmp);
  if (h_one <= 0.0 || rho0_one <= 0.0 || c0_one <= 0.0 || nu_one < 0.0)
    error->all(FLERR, "Incorrect args for pair_coeff sph/dem/drag: need H > 0, rho0 > 0, c0 > 0, nu >= 0");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cut[i][j] = h_one;
      rho0[i][j] = rho0_one;
      csound[i][j] = c0_one;
      visc[i][j] = nu_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairSPHDEMDrag::init_style()
{
  if (!atom->radius_flag || !atom->rho_flag)
    error->all(FLERR, "Pair sph/dem/drag requires per-atom radius and density (atom_style hybrid sphere sph)");
  if (!atom->mass)
    error->all(FLERR, "Pair sph/dem/drag requires per-type masses (the SPH fluid's volume is mass/rho)");
  if (!comm->ghost_velocity)
    error->all(FLERR, "Pair sph/dem/drag requires ghost velocities: comm_modify vel yes");
  if (domain->dimension == 2 && layer_axis == 2)
    error->all(FLERR, "Pair sph/dem/drag: layer axis z in 2D (the bed-normal axis is x or y)");
  if (exposure && layer_axis == 0)
    error->all(FLERR, "Pair sph/dem/drag: exposure needs the bed-normal axis y or z (the zero plane's normal)");
  if (fl_ustar > 0.0 && layer_axis == 0)
    error->all(FLERR, "Pair sph/dem/drag: fluctuations need the flow along x and the bed-normal axis y or z");
  const int n = atom->ntypes;
  fluid_type.assign(n + 1, 0);
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++)
      if (setflag[i][j]) fluid_type[i] = fluid_type[j] = 1;
  neighbor->add_request(this);
}

/* ----------------------------------------------------------------------
   type pairs without coefficients do not interact (the style alone, without
   hybrid/overlay, needs no coefficients for fluid-fluid or grain-grain pairs)
------------------------------------------------------------------------- */

double PairSPHDEMDrag::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    cut[i][j] = rho0[i][j] = csound[i][j] = visc[i][j] = bcoef[i][j] = 0.0;
  } else {
    bcoef[i][j] = csound[i][j] * csound[i][j] * rho0[i][j] / 7.0;
  }
  cut[j][i] = cut[i][j];
  rho0[j][i] = rho0[i][j];
  csound[j][i] = csound[i][j];
  visc[j][i] = visc[i][j];
  bcoef[j][i] = bcoef[i][j];
  return cut[i][j];
}

/* ----------------------------------------------------------------------
   no pairwise form: zero force and energy (so that compute group/group and
   pair/local run; they do not see this term)
------------------------------------------------------------------------- */

double PairSPHDEMDrag::single(int, int, int, int, double, double, double, double &fforce)
{
  fforce = 0.0;
  return 0.0;
}

/* ---------------------------------------------------------------------- */

int PairSPHDEMDrag::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    if (comm_what == COMM_PHI) {
      buf[m++] = phif[j];
    } else {
      const int nc = exposure ? 6 : 3;
      for (int k = 0; k < nc; k++) buf[m++] = react[j][k];
    }
  }
  return m;
}

void PairSPHDEMDrag::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    if (comm_what == COMM_PHI) {
      phif[i] = buf[m++];
    } else {
      const int nc = exposure ? 6 : 3;
      for (int k = 0; k < nc; k++) react[i][k] = buf[m++];
    }
  }
}

int PairSPHDEMDrag::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    if (comm_what == COMM_PHI)
      buf[m++] = phif[i];
    else
      for (int k = 0; k < NSUM; k++) buf[m++] = sums[i][k];
  }
  return m;
}

void PairSPHDEMDrag::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    if (comm_what == COMM_PHI) {
      phif[list[i]] += buf[m++];
    } else {
      double *s = sums[list[i]];
      for (int k = 0; k < NSUM; k++) s[k] += buf[m++];
    }
  }
}

/* ----------------------------------------------------------------------
   per-atom output for fix pair: "force" = the water's force on each owned grain at the last step (3 columns;
   0 for fluid atoms and grains without water)
------------------------------------------------------------------------- */

void *PairSPHDEMDrag::extract_peratom(const char *str, int &ncol)
{
  if (strcmp(str, "force") == 0) {
    ncol = 3;
    return (void *) fwater;
  }
  if (strcmp(str, "fluctuation") == 0) {
    ncol = 3;
    return (void *) fluct;
  }
  ncol = 0;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairSPHDEMDrag::memory_usage()
{
  return Pair::memory_usage() + (double) (NSUM + 13) * nmax * sizeof(double);
}

/* ----------------------------------------------------------------------
   keyword fluctuations: the random modes (splitmix64 hashes of seed, tag,
   component and mode: no state, no random-number stream to carry)
------------------------------------------------------------------------- */

static inline uint64_t splitmix64(uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

static inline double uniform01(uint64_t h)
{
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double PairSPHDEMDrag::unit_process(long long seed, long long tag, int component, double tau)
{
  const uint64_t base = splitmix64(splitmix64(static_cast<uint64_t>(seed)) ^ static_cast<uint64_t>(tag));
  const uint64_t c = splitmix64(base + static_cast<uint64_t>(component));
  const double wscale = atan(W_MAX);
  double sum = 0.0;
  for (int k = 0; k < NMODES; k++) {
    const double w = tan(wscale * uniform01(splitmix64(c + 2 * k)));      // |Cauchy|, truncated at W_MAX
    const double phase = 2.0 * M_PI * uniform01(splitmix64(c + 2 * k + 1));
    sum += cos(w * tau + phase);
  }
  return sum * sqrt(2.0 / NMODES);
}

void PairSPHDEMDrag::fluctuation(long long seed, long long tag, double t, double y, double r, double ustar,
                                 double depth, double ft, double fd, int dim, double *du)
{
  const double xi = (y < 0.0) ? 0.0 : ((y > depth) ? 1.0 : y / depth);
  const double amp = ustar * ((y < 0.0) ? exp(y / (fd * 2.0 * r)) : exp(-xi));
  // -<u'w'> = u*^2 (1 - xi): the correlation coefficient of the streamwise and bed-normal parts
  const double corr = -(1.0 - xi) * exp(2.0 * xi) / (D_U * D_W);
  const double tau = t * ustar / (ft * KAPPA * 2.0 * r);
  const double a = unit_process(seed, tag, 0, tau);
  const double b = unit_process(seed, tag, 1, tau);
  du[0] = D_U * amp * a;
  du[1] = (dim == 3) ? D_V * amp * unit_process(seed, tag, 2, tau) : 0.0;
  du[2] = D_W * amp * (corr * a + sqrt(1.0 - corr * corr) * b);
}
