/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/artstress

   Artificial stress of Monaghan (2000) as in Vetsch (2012), eqs 4.27-4.31,
   added to the momentum equation as an overlay to pair sph/taitwater:

     dv_i/dt += - sum_j m_j R_ij f_ij^n grad_i W_ij
     f_ij    = W(r_ij, h) / W(ds, h)                                 (4.28)
     R_ij    = R_i + R_j,  R_k = eps |p_k| / rho_k^2 if p_k < 0, else 0
                                                          (4.29, 4.30)
     R_ij    = eps_pos (p_i/rho_i^2 + p_j/rho_j^2) if p_i > 0 and p_j > 0
                                                                (4.31)
   p from the Tait equation (4.17) with gamma = 7, B = c0^2 rho0 / 7, as
   in sph/taitwater. W is the Lucy kernel with support h (that of
   sph/taitwater). The force is central and antisymmetric; the virial is
   tallied, no energy.
------------------------------------------------------------------------- */

#include "pair_sph_artstress.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairSPHArtStress::PairSPHArtStress(LAMMPS *lmp) : Pair(lmp)
{
  if (atom->rho_flag != 1)
    error->all(FLERR, "Pair sph/artstress requires atom attribute density, e.g. in atom_style sph");
  restartinfo = 0;
  single_enable = 0;
  writedata = 0;
  rho0 = B = nullptr;
  cut = epsneg = epspos = expn = dsp = wds = nullptr;
}

PairSPHArtStress::~PairSPHArtStress()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(rho0);
    memory->destroy(B);
    memory->destroy(cut);
    memory->destroy(epsneg);
    memory->destroy(epspos);
    memory->destroy(expn);
    memory->destroy(dsp);
    memory->destroy(wds);
  }
}

/* ---------------------------------------------------------------------- */

double PairSPHArtStress::lucy_w(double r, double h, int dim)
{
  if (r >= h) return 0.0;
  const double q = r / h;
  const double u = 1.0 - q;
  const double norm = (dim == 3) ? 2.0889086280811262819e0 / (h * h * h) : 1.5915494309189533576e0 / (h * h);
  return norm * (1.0 + 3.0 * q) * u * u * u;
}

/* ---------------------------------------------------------------------- */

void PairSPHArtStress::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double **f = atom->f;
  double *rho = atom->rho;
  double *mass = atom->mass;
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
    const double imass = mass[itype];

    double tmp = rho[i] / rho0[itype];
    double pi = tmp * tmp * tmp;
    pi = B[itype] * (pi * pi * tmp - 1.0);
    const double pri = pi / (rho[i] * rho[i]);

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype]) continue;

      tmp = rho[j] / rho0[jtype];
      double pj = tmp * tmp * tmp;
      pj = B[jtype] * (pj * pj * tmp - 1.0);
      const double prj = pj / (rho[j] * rho[j]);

      double R;
      if (pi > 0.0 && pj > 0.0) {
        R = epspos[itype][jtype] * (pri + prj);
      } else {
        R = 0.0;
        if (pi < 0.0) R -= epsneg[itype][jtype] * pri;
        if (pj < 0.0) R -= epsneg[itype][jtype] * prj;
      }
      if (R == 0.0) continue;

      const double h = cut[itype][jtype];
      const double r = sqrt(rsq);
      const double ih = 1.0 / h;
      const double ihsq = ih * ih;
      double wfd = h - r;
      if (dim == 3)
        wfd = -25.066903536973515383e0 * wfd * wfd * ihsq * ihsq * ihsq * ih;
      else
        wfd = -19.098593171027440292e0 * wfd * wfd * ihsq * ihsq * ihsq;
      const double ratio = lucy_w(r, h, dim) * wds[itype][jtype];
      const double n = expn[itype][jtype];
      double fab;
      if (n == 4.0) {
        fab = ratio * ratio;
        fab *= fab;
      } else {
        fab = pow(ratio, n);
      }

      const double fpair = -imass * mass[jtype] * R * fab * wfd;

      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair;
        f[j][1] -= dely * fpair;
        f[j][2] -= delz * fpair;
      }
      if (evflag) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fpair, delx, dely, delz);
    }
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ---------------------------------------------------------------------- */

void PairSPHArtStress::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(rho0, n + 1, "pair:rho0");
  memory->create(B, n + 1, "pair:B");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(epsneg, n + 1, n + 1, "pair:epsneg");
  memory->create(epspos, n + 1, n + 1, "pair:epspos");
  memory->create(expn, n + 1, n + 1, "pair:expn");
  memory->create(dsp, n + 1, n + 1, "pair:ds");
  memory->create(wds, n + 1, n + 1, "pair:wds");
  for (int i = 0; i <= n; i++) {
    rho0[i] = 1.0;
    B[i] = 0.0;
  }
}

/* ---------------------------------------------------------------------- */

void PairSPHArtStress::settings(int narg, char ** /*arg*/)
{
  if (narg != 0) error->all(FLERR, "Illegal number of arguments for pair_style sph/artstress");
}

/* ----------------------------------------------------------------------
   pair_coeff I J rho0 c0 epsilon n h ds [eps_pos]
------------------------------------------------------------------------- */

void PairSPHArtStress::coeff(int narg, char **arg)
{
  if (narg != 8 && narg != 9)
    error->all(FLERR, "Incorrect args for pair_style sph/artstress coefficients: "
               "I J rho0 c0 epsilon n h ds [eps_pos]");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double eps_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double n_one = utils::numeric(FLERR, arg[5], false, lmp);
  const double cut_one = utils::numeric(FLERR, arg[6], false, lmp);
  const double ds_one = utils::numeric(FLERR, arg[7], false, lmp);
  const double epspos_one = (narg == 9) ? utils::numeric(FLERR, arg[8], false, lmp) : 0.01;
  if (rho0_one <= 0.0 || c0_one <= 0.0 || cut_one <= 0.0 || ds_one <= 0.0 || ds_one >= cut_one)
    error->all(FLERR, "Incorrect args for pair_style sph/artstress coefficients: need rho0, c0 > 0 "
               "and 0 < ds < h");
  if (eps_one < 0.0 || epspos_one < 0.0 || n_one <= 0.0)
    error->all(FLERR, "Incorrect args for pair_style sph/artstress coefficients: need epsilon, "
               "eps_pos >= 0 and n > 0");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    rho0[i] = rho0_one;
    B[i] = c0_one * c0_one * rho0_one / 7.0;
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      epsneg[i][j] = eps_one;
      epspos[i][j] = epspos_one;
      expn[i][j] = n_one;
      cut[i][j] = cut_one;
      dsp[i][j] = ds_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

double PairSPHArtStress::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/artstress coeffs are not set");
  cut[j][i] = cut[i][j];
  epsneg[j][i] = epsneg[i][j];
  epspos[j][i] = epspos[i][j];
  expn[j][i] = expn[i][j];
  dsp[j][i] = dsp[i][j];
  wds[i][j] = wds[j][i] = 1.0 / lucy_w(dsp[i][j], cut[i][j], domain->dimension);
  return cut[i][j];
}
