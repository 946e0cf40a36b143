/* ----------------------------------------------------------------------
   lmpsed plugin: pair style mlj

   Modified Lennard-Jones force of Mueller et al. (2004) as used by
   Vetsch (2012) between SPH fluid particles and DEM grains:
     normal force        (4.116) with the fluid-sphere transformation (8.20-8.21)
     repulsive-only form (8.23) when D_w = d_w0
     potential energy    V(x) = int_x^R F dx'   (consistent with 8.22/8.24)
     viscous friction    (4.133) -mu_v |F_n| tanh(eta |v_t|) e_t at the contact
                         point (grain spin included), with its torque
     normal damping      (4.49)  -d (v_rel . n) n
   The surface distance is delta = r_ij - (radius_i + radius_j); SPH fluid
   particles carry radius 0, so delta is the distance from the grain surface.
------------------------------------------------------------------------- */

#include "pair_mlj.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

PairMLJ::PairMLJ(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 1;
  restartinfo = 0;
  writedata = 0;
  kstiff = d0 = dcut = muv = eta = damp = kscale = nullptr;
  maxrad = nullptr;
}

PairMLJ::~PairMLJ()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kstiff);
    memory->destroy(d0);
    memory->destroy(dcut);
    memory->destroy(muv);
    memory->destroy(eta);
    memory->destroy(damp);
    memory->destroy(kscale);
    delete[] maxrad;
  }
}

double PairMLJ::mlj_force(double x, double R, double r0, double k)
{
  if (x >= R) return 0.0;
  const double u = R - x;
  const double a = R - r0;
  const double c = k / (R * R * (2.0 * R - r0) * r0);
  return c * (u * u * u * u - a * a * u * u);
}

double PairMLJ::mlj_energy(double x, double R, double r0, double k)
{
  if (x >= R) return 0.0;
  const double u = R - x;
  const double a = R - r0;
  const double c = k / (R * R * (2.0 * R - r0) * r0);
  return c * (u * u * u * u * u / 5.0 - a * a * u * u * u / 3.0);
}

void PairMLJ::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double *radius = atom->radius;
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

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype] || rsq == 0.0) continue;

      const double r = sqrt(rsq);
      const double rs = radius[i] + radius[j];
      const double R = dcut[itype][jtype] + rs;
      if (r >= R) continue;    // (4.115): inactive

      const double r0 = d0[itype][jtype] + rs;
      contact(i, j, itype, jtype, delx, dely, delz, r, R, r0, stiffness_of(i, j, itype, jtype, rs), eflag,
              nlocal, newton_pair);
    }
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   one fluid-grain contact of stiffness k: MLJ normal force, damping, viscous
   friction with its torque, Newton's third law, energy and virial tally
   (shared by mlj and mlj/pressure, which differ only in how k is set)
------------------------------------------------------------------------- */

double PairMLJ::stiffness_of(int, int, int itype, int jtype, double)
{
  return kstiff[itype][jtype] * kscale[itype][jtype];
}

void PairMLJ::contact(int i, int j, int itype, int jtype, double delx, double dely, double delz, double r,
                      double R, double r0, double k, int eflag, int nlocal, int newton_pair)
{
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;

  const double fn = mlj_force(r, R, r0, k);
  const double rinv = 1.0 / r;
  const double nx = delx * rinv, ny = dely * rinv, nz = delz * rinv;

  // relative velocity of i with respect to j at the contact point
  const double vrx = v[i][0] - v[j][0];
  const double vry = v[i][1] - v[j][1];
  const double vrz = v[i][2] - v[j][2];
  const double vnn = vrx * nx + vry * ny + vrz * nz;

  // normal: MLJ + damping
  double fnormal = fn - damp[itype][jtype] * vnn;
  double fx = fnormal * nx, fy = fnormal * ny, fz = fnormal * nz;

  // viscous friction (4.133) at the grain surface, spin included
  double tx = 0.0, ty = 0.0, tz = 0.0;
  const double mu = muv[itype][jtype];
  if (mu > 0.0) {
    const double wrx = radius[i] * omega[i][0] + radius[j] * omega[j][0];
    const double wry = radius[i] * omega[i][1] + radius[j] * omega[j][1];
    const double wrz = radius[i] * omega[i][2] + radius[j] * omega[j][2];
    // v_rel = v_i - v_j - (R_i w_i + R_j w_j) x n, tangential part
    const double vtx = vrx - vnn * nx - (wry * nz - wrz * ny);
    const double vty = vry - vnn * ny - (wrz * nx - wrx * nz);
    const double vtz = vrz - vnn * nz - (wrx * ny - wry * nx);
    const double vt = sqrt(vtx * vtx + vty * vty + vtz * vtz);
    if (vt > 0.0) {
      const double ft = mu * fabs(fn) * tanh(eta[itype][jtype] * vt) / vt;
      const double fsx = -ft * vtx, fsy = -ft * vty, fsz = -ft * vtz;
      fx += fsx;
      fy += fsy;
      fz += fsz;
      // torque = -radius * (n x f_s) on both partners
      tx = ny * fsz - nz * fsy;
      ty = nz * fsx - nx * fsz;
      tz = nx * fsy - ny * fsx;
    }
  }

  f[i][0] += fx;
  f[i][1] += fy;
  f[i][2] += fz;
  torque[i][0] -= radius[i] * tx;
  torque[i][1] -= radius[i] * ty;
  torque[i][2] -= radius[i] * tz;
  if (newton_pair || j < nlocal) {
    f[j][0] -= fx;
    f[j][1] -= fy;
    f[j][2] -= fz;
    torque[j][0] -= radius[j] * tx;
    torque[j][1] -= radius[j] * ty;
    torque[j][2] -= radius[j] * tz;
  }

  if (evflag) {
    const double evdwl = eflag ? mlj_energy(r, R, r0, k) : 0.0;
    ev_tally_xyz(i, j, nlocal, newton_pair, evdwl, 0.0, fx, fy, fz, delx, dely, delz);
  }
}

void PairMLJ::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(kstiff, n, n, "pair:k");
  memory->create(d0, n, n, "pair:d0");
  memory->create(dcut, n, n, "pair:dcut");
  memory->create(muv, n, n, "pair:muv");
  memory->create(eta, n, n, "pair:eta");
  memory->create(damp, n, n, "pair:damp");
  memory->create(kscale, n, n, "pair:kscale");
  maxrad = new double[n];
}

void PairMLJ::settings(int narg, char ** /*arg*/)
{
  if (narg != 0) error->all(FLERR, "Illegal pair_style mlj command: no arguments expected");
}

/* ----------------------------------------------------------------------
   the optional "friction mu_v eta" and "damping d" keywords of pair_coeff
   (mlj and mlj/pressure); returns the index after the keyword, or iarg if
   arg[iarg] is neither
------------------------------------------------------------------------- */

int PairMLJ::contact_keyword(int iarg, int narg, char **arg, const char *style, double &mu, double &eta_,
                             double &dmp)
{
  if (strcmp(arg[iarg], "friction") == 0) {
    if (iarg + 3 > narg) error->all(FLERR, "pair_coeff {}: friction needs mu_v eta", style);
    mu = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    eta_ = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
    if (mu < 0.0 || eta_ < 0.0) error->all(FLERR, "pair_coeff {}: mu_v and eta must be >= 0", style);
    return iarg + 3;
  }
  if (strcmp(arg[iarg], "damping") == 0) {
    if (iarg + 2 > narg) error->all(FLERR, "pair_coeff {}: damping needs a coefficient", style);
    dmp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (dmp < 0.0) error->all(FLERR, "pair_coeff {}: damping must be >= 0", style);
    return iarg + 2;
  }
  return iarg;
}

/* pair_coeff I J k d_w0 D_w [friction mu_v eta] [damping d] */
void PairMLJ::coeff(int narg, char **arg)
{
  if (narg < 5) error->all(FLERR, "Incorrect args for pair_coeff mlj: I J k d_w0 D_w [friction mu_v eta] [damping d]");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double k_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double d0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double dc_one = utils::numeric(FLERR, arg[4], false, lmp);
  double mu_one = 0.0, eta_one = 0.0, damp_one = 0.0;
  if (k_one < 0.0) error->all(FLERR, "pair_coeff mlj: k must be >= 0");
  if (d0_one <= 0.0) error->all(FLERR, "pair_coeff mlj: d_w0 must be > 0");
  if (dc_one < d0_one) error->all(FLERR, "pair_coeff mlj: D_w must be >= d_w0");

  int iarg = 5;
  while (iarg < narg) {
    const int next = contact_keyword(iarg, narg, arg, "mlj", mu_one, eta_one, damp_one);
    if (next > iarg) {
      iarg = next;
    } else
      error->all(FLERR, "pair_coeff mlj: unknown keyword {}", arg[iarg]);
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kstiff[i][j] = k_one;
      d0[i][j] = d0_one;
      dcut[i][j] = dc_one;
      muv[i][j] = mu_one;
      eta[i][j] = eta_one;
      damp[i][j] = damp_one;
      kscale[i][j] = 1.0;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairMLJ::init_style()
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag) error->all(FLERR, "Pair mlj requires atom style sphere (e.g. hybrid sphere sph)");
  // friction and damping need the partner's velocity (and spin) on ghost atoms
  int dissipative = 0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j] && (muv[i][j] > 0.0 || damp[i][j] > 0.0)) dissipative = 1;
  if (dissipative && !comm->ghost_velocity)
    error->all(FLERR, "Pair mlj with friction or damping requires ghost velocities: comm_modify vel yes");

  // largest radius per type, for the neighbour cut-off
  const int n = atom->ntypes + 1;
  double *local = new double[n];
  for (int t = 0; t < n; t++) local[t] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local, maxrad, n, MPI_DOUBLE, MPI_MAX, world);
  delete[] local;

  neighbor->add_request(this);
}

double PairMLJ::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair coeffs are not set");
  kstiff[j][i] = kstiff[i][j];
  d0[j][i] = d0[i][j];
  dcut[j][i] = dcut[i][j];
  muv[j][i] = muv[i][j];
  eta[j][i] = eta[i][j];
  damp[j][i] = damp[i][j];
  kscale[j][i] = kscale[i][j];
  return dcut[i][j] + maxrad[i] + maxrad[j];
}

double PairMLJ::single(int i, int j, int itype, int jtype, double rsq, double, double, double &fforce)
{
  const double r = sqrt(rsq);
  const double rs = atom->radius[i] + atom->radius[j];
  const double R = dcut[itype][jtype] + rs;
  const double r0 = d0[itype][jtype] + rs;
  const double k = kstiff[itype][jtype] * kscale[itype][jtype];
  fforce = (r > 0.0) ? mlj_force(r, R, r0, k) / r : 0.0;
  return mlj_energy(r, R, r0, k);
}

void *PairMLJ::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "k") == 0) return (void *) kstiff;
  if (strcmp(str, "kscale") == 0) return (void *) kscale;
  if (strcmp(str, "d_w0") == 0) return (void *) d0;
  if (strcmp(str, "D_w") == 0) return (void *) dcut;
  if (strcmp(str, "mu_v") == 0) return (void *) muv;
  return nullptr;
}
