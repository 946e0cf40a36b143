/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/mixing_length

   Turbulence closure for open-channel flow, an overlay to pair
   sph/taitwater or sph/taitwater/morris: Prandtl's mixing-length eddy
   viscosity with the free-surface damping of Nezu & Nakagawa (1993),

     nu_t,i = l_i^2 |S_i|,  l_i = K y_i sqrt(1 - y_i/H)  (0 < y_i < H; else 0)
     y_i = x_i[axis] - YB,  |S_i| = sqrt(2 S_ab S_ab),  S = (G + G^T) / 2
     G_i,ab = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b,  V_j = m_j / rho_j

   applied in the viscous form of Morris, Fox & Zhu (1997) with the
   per-atom viscosity mu_i = rho_i nu_t,i:

     f_i += m_i m_j (mu_i + mu_j) / (rho_i rho_j) (1/r dW/dr) (v_i - v_j)
     de_i = de_j += -1/2 m_i m_j (mu_i + mu_j) / (rho_i rho_j) (1/r dW/dr) |v_i - v_j|^2

   (as sph/taitwater/morris with 2 mu -> mu_i + mu_j; v = vest). Lucy
   kernel of support h. Two passes as pair eam: the gradient over the half
   list (reverse communication of the partners' sums with newton on), nu_t
   of the owned atoms, forward communication of nu_t, then the forces.
   Only the type pairs set by pair_coeff enter either pass. Keyword
   gradient corrected: G_i A_i^-1 instead of G_i, with the renormalisation
   A_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij (exact for a linear velocity
   field also where the kernel support is truncated). Keyword forces no:
   the gradient pass and nu_t only, for pair sph/taitwater/delta ... eddy,
   which adds the eddy viscosity in its own loop (listed after this style
   in hybrid/overlay).
------------------------------------------------------------------------- */

#include "pair_sph_mixing_length.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "sph_common.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;
using sph_common::lucy_wfd;

namespace {
// minimum determinant of the renormalisation matrix A (dimensionless, ~identity in the bulk, ~1/2 at a plane
// free surface) below which the plain gradient is kept
constexpr double DETMIN2 = 1.0e-2;
constexpr double DETMIN3 = 1.0e-3;
}    // namespace

/* ---------------------------------------------------------------------- */

PairSPHMixingLength::PairSPHMixingLength(LAMMPS *lmp) : Pair(lmp)
{
  if ((atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Pair sph/mixing_length requires atom attributes density and vest (atom_style sph)");
  restartinfo = 0;
  single_enable = 0;
  writedata = 0;
  kappa = 0.41;
  axis = -1;
  ybed = 0.0;
  depth = 0.0;
  numax = 0.0;
  corrected = 0;
  cut = nullptr;
  active = nullptr;
  nmax = 0;
  grad = nullptr;
  smag = nut = vol = nullptr;
  ncomp = 9;
  for (int k = 0; k < 15; k++) cidx[k] = k;
  comm_forward = 1;
  comm_reverse = 9;
  forces = 1;
  ncompute = 0.0;
}

/* ---------------------------------------------------------------------- */

PairSPHMixingLength::~PairSPHMixingLength()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(active);
  }
  memory->destroy(grad);
  memory->destroy(smag);
  memory->destroy(nut);
  memory->destroy(vol);
}

/* ---------------------------------------------------------------------- */

void PairSPHMixingLength::grow_work()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(grad);
    memory->destroy(smag);
    memory->destroy(nut);
    memory->destroy(vol);
    memory->create(grad, nmax, 15, "pair:sph/mixing_length:grad");
    memory->create(vol, nmax, "pair:sph/mixing_length:vol");
    memory->create(smag, nmax, "pair:sph/mixing_length:smag");
    memory->create(nut, nmax, "pair:sph/mixing_length:nut");
  }
}

/* ----------------------------------------------------------------------
   the components of grad[] a run uses (2D: G xx xy yx yy, A xx yy xy;
   3D: all), for the loop below and the reverse communication
------------------------------------------------------------------------- */

namespace {
constexpr int IDX2[7] = {0, 1, 3, 4, 9, 10, 12};
constexpr int IDX3[15] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14};
}    // namespace

void PairSPHMixingLength::set_components()
{
  const int dim = domain->dimension;
  ncomp = (dim == 2) ? (corrected ? 7 : 4) : (corrected ? 15 : 9);
  for (int k = 0; k < ncomp; k++) cidx[k] = (dim == 2) ? IDX2[k] : IDX3[k];
  comm_reverse = ncomp;
}

/* ----------------------------------------------------------------------
   G_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij (and A_i) over the set pairs of
   the half list; the owned atom's sums in registers, the partner's in memory
------------------------------------------------------------------------- */

template <int DIM, int CORR> void PairSPHMixingLength::gradient_loop()
{
  constexpr int NG = (DIM == 2) ? 4 : 9;
  constexpr int NC = NG + (CORR ? ((DIM == 2) ? 3 : 6) : 0);
  const int *idx = (DIM == 2) ? IDX2 : IDX3;
  double **x = atom->x;
  double **vest = atom->vest;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double vxi = vest[i][0], vyi = vest[i][1], vzi = vest[i][2];
    const double voli = vol[i];
    const int *activei = active[itype];
    const double *cutsqi = cutsq[itype];
    const double *cuti = cut[itype];
    double gi[NC];
    for (int k = 0; k < NC; k++) gi[k] = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      if (!activei[jtype]) continue;
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = (DIM == 3) ? zi - x[j][2] : 0.0;
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;
      const double wfd = lucy_wfd(sqrt(rsq), cuti[jtype], DIM);
      // grad_i W_ij = wfd (x_i - x_j), grad_j W_ji = -grad_i W_ij: with dv = v_j - v_i the pair adds
      // T = dv (x) wfd del to G_i (times V_j) and to G_j (times V_i);
      // A: (x_j - x_i) (x) grad_i W_ij = -wfd del (x) del, the same for the pair seen from j
      const double gx = wfd * delx, gy = wfd * dely, gz = wfd * delz;
      const double dvx = vest[j][0] - vxi, dvy = vest[j][1] - vyi;
      double t[NC];
      if (DIM == 2) {
        t[0] = dvx * gx;
        t[1] = dvx * gy;
        t[2] = dvy * gx;
        t[3] = dvy * gy;
        if (CORR) {
          t[4] = -gx * delx;
          t[5] = -gy * dely;
          t[6] = -gx * dely;
        }
      } else {
        const double dvz = vest[j][2] - vzi;
        t[0] = dvx * gx;
        t[1] = dvx * gy;
        t[2] = dvx * gz;
        t[3] = dvy * gx;
        t[4] = dvy * gy;
        t[5] = dvy * gz;
        t[6] = dvz * gx;
        t[7] = dvz * gy;
        t[8] = dvz * gz;
        if (CORR) {
          t[NG + 0] = -gx * delx;
          t[NG + 1] = -gy * dely;
          t[NG + 2] = -gz * delz;
          t[NG + 3] = -gx * dely;
          t[NG + 4] = -gx * delz;
          t[NG + 5] = -gy * delz;
        }
      }
      const double volj = vol[j];
      for (int k = 0; k < NC; k++) gi[k] += volj * t[k];
      if (newton_pair || j < nlocal) {
        double *gj = grad[j];
        for (int k = 0; k < NC; k++) gj[idx[k]] += voli * t[k];
      }
    }
    double *g = grad[i];
    for (int k = 0; k < NC; k++) g[idx[k]] += gi[k];
  }
}

/* ----------------------------------------------------------------------
   pass 1: G (and A) of every owned atom, then |S| and nu_t of the owned
   atoms, nu_t to the ghosts
------------------------------------------------------------------------- */

void PairSPHMixingLength::gradient_pass()
{
  double **x = atom->x;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  if (nall > 0) memset(&grad[0][0], 0, sizeof(double) * 15 * nall);
  for (int i = 0; i < nall; i++) vol[i] = mass[type[i]] / rho[i];

  if (dim == 2) {
    if (corrected)
      gradient_loop<2, 1>();
    else
      gradient_loop<2, 0>();
  } else {
    if (corrected)
      gradient_loop<3, 1>();
    else
      gradient_loop<3, 0>();
  }

  if (newton_pair) comm->reverse_comm(this);

  double numax_local = 0.0;
  for (int i = 0; i < nlocal; i++) {
    double *g = grad[i];
    if (corrected) renormalise(g, dim);
    // 2 S:S with S = (G + G^T)/2: diagonal G_aa^2, off-diagonal pairs (G_ab + G_ba)^2 / 2 each (twice)
    const double sxy = g[1] + g[3], sxz = g[2] + g[6], syz = g[5] + g[7];
    const double s2 = 2.0 * (g[0] * g[0] + g[4] * g[4] + g[8] * g[8]) + sxy * sxy + sxz * sxz + syz * syz;
    const double s = sqrt(s2);
    smag[i] = s;
    const double y = x[i][axis] - ybed;
    double nu = 0.0;
    if (y > 0.0 && y < depth) {
      const double lsq = kappa * kappa * y * y * (1.0 - y / depth);
      nu = lsq * s;
    }
    nut[i] = nu;
    if (nu > numax_local) numax_local = nu;
  }
  MPI_Allreduce(&numax_local, &numax, 1, MPI_DOUBLE, MPI_MAX, world);

  comm->forward_comm(this);
}

/* ----------------------------------------------------------------------
   G <- G A^-1 (A symmetric: entries 9..14 = xx yy zz xy xz yz); left as it is
   where A is nearly singular (an isolated particle or a line of them)
------------------------------------------------------------------------- */

void PairSPHMixingLength::renormalise(double *g, int dim)
{
  const double *a = g + 9;
  double inv[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  if (dim == 2) {
    const double det = a[0] * a[1] - a[3] * a[3];
    if (!(det > DETMIN2)) return;
    inv[0] = a[1] / det;
    inv[4] = a[0] / det;
    inv[1] = inv[3] = -a[3] / det;
  } else {
    const double c00 = a[1] * a[2] - a[5] * a[5];
    const double c01 = a[4] * a[5] - a[3] * a[2];
    const double c02 = a[3] * a[5] - a[4] * a[1];
    const double det = a[0] * c00 + a[3] * c01 + a[4] * c02;
    if (!(det > DETMIN3)) return;
    inv[0] = c00 / det;
    inv[1] = inv[3] = c01 / det;
    inv[2] = inv[6] = c02 / det;
    inv[4] = (a[0] * a[2] - a[4] * a[4]) / det;
    inv[5] = inv[7] = (a[3] * a[4] - a[0] * a[5]) / det;
    inv[8] = (a[0] * a[1] - a[3] * a[3]) / det;
  }
  double r[9];
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      r[3 * p + q] = g[3 * p] * inv[q] + g[3 * p + 1] * inv[3 + q] + g[3 * p + 2] * inv[6 + q];
  for (int k = 0; k < 9; k++) g[k] = r[k];
}

/* ----------------------------------------------------------------------
   pass 2: the Morris viscous force with mu_i + mu_j = rho_i nu_i + rho_j nu_j
------------------------------------------------------------------------- */

void PairSPHMixingLength::force_pass()
{
  double **x = atom->x;
  double **f = atom->f;
  double **vest = atom->vest;
  double *mass = atom->mass;
  double *desph = atom->esph_flag ? atom->desph : nullptr;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double vxi = vest[i][0], vyi = vest[i][1], vzi = vest[i][2];
    const double imass = mass[itype];
    const double nui = nut[i], mnui = imass * nui, voli = vol[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, dei = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      if (!active[itype][jtype]) continue;
      const double nuj = nut[j];
      if (nui == 0.0 && nuj == 0.0) continue;
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype] || rsq == 0.0) continue;
      const double wfd = lucy_wfd(sqrt(rsq), cut[itype][jtype], dim);
      // m_i m_j (mu_i + mu_j) / (rho_i rho_j) = m_i nu_i V_j + m_j nu_j V_i
      const double fvisc = (mnui * vol[j] + mass[jtype] * nuj * voli) * wfd;
      const double velx = vxi - vest[j][0];
      const double vely = vyi - vest[j][1];
      const double velz = vzi - vest[j][2];
      const double fx = velx * fvisc, fy = vely * fvisc, fz = velz * fvisc;
      const double deltaE = -0.5 * fvisc * (velx * velx + vely * vely + velz * velz);
      fxi += fx;
      fyi += fy;
      fzi += fz;
      dei += deltaE;
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
        if (desph) desph[j] += deltaE;
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    if (desph) desph[i] += dei;
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHMixingLength::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  grow_work();
  gradient_pass();
  ncompute += 1.0;
  if (forces) force_pass();
  // viscous forces do not contribute to the virial (as in the LAMMPS SPH styles)
}

/* ---------------------------------------------------------------------- */

void PairSPHMixingLength::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(active, n + 1, n + 1, "pair:active");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      active[i][j] = 0;
      cut[i][j] = cutsq[i][j] = 0.0;
    }
}

/* ----------------------------------------------------------------------
   pair_style sph/mixing_length [kappa K] [axis x|y|z] bed YB depth H
                                [gradient plain|corrected]
------------------------------------------------------------------------- */

void PairSPHMixingLength::settings(int narg, char **arg)
{
  const char *usage = "sph/mixing_length kappa K axis x|y|z bed YB depth H [gradient plain|corrected] [forces yes|no]";
  kappa = 0.41;
  corrected = 0;
  forces = 1;
  axis = (domain->dimension == 2) ? 1 : 2;
  int have_bed = 0, have_depth = 0;
  int iarg = 0;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Illegal pair_style command: {}", usage);
    if (strcmp(arg[iarg], "kappa") == 0) {
      kappa = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    } else if (strcmp(arg[iarg], "axis") == 0) {
      if (strcmp(arg[iarg + 1], "x") == 0)
        axis = 0;
      else if (strcmp(arg[iarg + 1], "y") == 0)
        axis = 1;
      else if (strcmp(arg[iarg + 1], "z") == 0)
        axis = 2;
      else
        error->all(FLERR, "Illegal pair_style sph/mixing_length command: axis {} (expected x, y or z)",
                   arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "gradient") == 0) {
      if (strcmp(arg[iarg + 1], "plain") == 0)
        corrected = 0;
      else if (strcmp(arg[iarg + 1], "corrected") == 0)
        corrected = 1;
      else
        error->all(FLERR, "Illegal pair_style sph/mixing_length command: gradient {} (expected plain or "
                   "corrected)", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "forces") == 0) {
      forces = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    } else if (strcmp(arg[iarg], "bed") == 0) {
      ybed = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      have_bed = 1;
    } else if (strcmp(arg[iarg], "depth") == 0) {
      depth = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      have_depth = 1;
    } else {
      error->all(FLERR, "Illegal pair_style sph/mixing_length command: unknown keyword {} ({})", arg[iarg],
                 usage);
    }
    iarg += 2;
  }
  if (!have_bed || !have_depth)
    error->all(FLERR, "Illegal pair_style sph/mixing_length command: bed and depth are required ({})", usage);
  if (kappa < 0.0) error->all(FLERR, "Illegal pair_style sph/mixing_length command: kappa must be >= 0");
  if (depth <= 0.0) error->all(FLERR, "Illegal pair_style sph/mixing_length command: depth must be > 0");
  if (domain->dimension == 2 && axis == 2)
    error->all(FLERR, "Illegal pair_style sph/mixing_length command: axis z in a 2D simulation");
  set_components();
}

/* ----------------------------------------------------------------------
   pair_coeff I J h     (h = 0: the type pair takes no part)
------------------------------------------------------------------------- */

void PairSPHMixingLength::coeff(int narg, char **arg)
{
  if (narg != 3) error->all(FLERR, "Incorrect args for pair_style sph/mixing_length coefficients: I J h");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double cut_one = utils::numeric(FLERR, arg[2], false, lmp);
  if (cut_one < 0.0)
    error->all(FLERR, "Incorrect args for pair_style sph/mixing_length coefficients: need h > 0 (or 0: off)");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cut[i][j] = cut_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairSPHMixingLength::init_style()
{
  if (axis >= domain->dimension)
    error->all(FLERR, "Pair sph/mixing_length: axis z in a 2D simulation");
  set_components();
  neighbor->add_request(this);
}

/* ----------------------------------------------------------------------
   a type pair without pair_coeff (no mixing) or with h = 0 takes no part
------------------------------------------------------------------------- */

double PairSPHMixingLength::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    cut[i][j] = cut[j][i] = 0.0;
    active[i][j] = active[j][i] = 0;
    return 0.0;
  }
  cut[j][i] = cut[i][j];
  active[i][j] = active[j][i] = (cut[i][j] > 0.0) ? 1 : 0;
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

int PairSPHMixingLength::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  for (int i = 0; i < n; i++) buf[i] = nut[list[i]];
  return n;
}

void PairSPHMixingLength::unpack_forward_comm(int n, int first, double *buf)
{
  for (int i = 0; i < n; i++) nut[first + i] = buf[i];
}

int PairSPHMixingLength::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < ncomp; k++) buf[m++] = grad[i][cidx[k]];
  return m;
}

void PairSPHMixingLength::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    double *g = grad[list[i]];
    for (int k = 0; k < ncomp; k++) g[cidx[k]] += buf[m++];
  }
}

/* ----------------------------------------------------------------------
   global: nu_max (max nu_t over all atoms at the last compute), kappa,
   depth, bed; per type pair: cut
------------------------------------------------------------------------- */

void *PairSPHMixingLength::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "nu_max") == 0) return (void *) &numax;
  if (strcmp(str, "kappa") == 0) return (void *) &kappa;
  if (strcmp(str, "depth") == 0) return (void *) &depth;
  if (strcmp(str, "bed") == 0) return (void *) &ybed;
  if (strcmp(str, "compute_count") == 0) return (void *) &ncompute;
  if (strcmp(str, "forces") == 0) return (void *) &forces;
  dim = 2;
  if (strcmp(str, "cut") == 0) return (void *) cut;
  return nullptr;
}

/* ----------------------------------------------------------------------
   per atom (owned atoms, values of the last compute; fix pair):
   nu_t [m^2/s], strain = |S| [1/s], velgrad = G (9 columns, G_ab = dv_a/dx_b
   at column 3 a + b)
------------------------------------------------------------------------- */

void *PairSPHMixingLength::extract_peratom(const char *str, int &ncol)
{
  ncol = 0;
  if (strcmp(str, "nu_t") == 0) return (void *) nut;
  if (strcmp(str, "strain") == 0) return (void *) smag;
  if (strcmp(str, "velgrad") == 0) {
    ncol = 9;
    return (void *) grad;
  }
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairSPHMixingLength::memory_usage()
{
  return Pair::memory_usage() + 18.0 * nmax * sizeof(double);
}
