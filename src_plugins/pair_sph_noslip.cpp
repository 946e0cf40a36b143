/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/noslip

   Overlay to pair sph/taitwater (Monaghan artificial viscosity) or
   sph/taitwater/morris (Morris viscosity) for the pairs of a fluid
   particle f and a moving wall particle w (the group of a fix sph/moving
   with "noslip viscous"). That fix leaves the wall particle's vest at the
   body's velocity v_w, which the base style uses in the continuity
   equation and in its viscous term, and stores the mirrored velocity
   v~_w = 2 v_w - <v_f> (Adami, Hu & Adams 2012, eq. 23) separately. This
   style adds the difference of the viscous pair force

     f_f += F_visc(v_f - v~_w) - F_visc(v_f - v_w)      (and -f to w)

   so that the viscous term sees the no-slip velocity and the continuity
   equation the wall's own (Adami et al. 2012 use the extrapolated velocity
   in the viscous term only). Momentum is exchanged pairwise; the reaction
   on w goes to the body through the fix that moves it. Nothing is added to
   drho, energies or the virial.
------------------------------------------------------------------------- */

#include "pair_sph_noslip.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "sph_common.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

PairSPHNoslip::PairSPHNoslip(LAMMPS *lmp) : Pair(lmp), wallfix(nullptr), wallbit(0), model(0)
{
  if ((atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Pair sph/noslip requires atom attributes density and vest (atom_style sph)");
  restartinfo = 0;
  single_enable = 0;
  writedata = 0;
  cut = visc = csum = nullptr;
}

PairSPHNoslip::~PairSPHNoslip()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(visc);
    memory->destroy(csum);
  }
}

void PairSPHNoslip::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!wallfix) error->all(FLERR, "Pair sph/noslip: fix ID {} does not exist", fixid);
  int dim_ = 0;
  double **vwall = (double **) wallfix->extract("vwall", dim_);
  if (!vwall) error->all(FLERR, "Pair sph/noslip: fix {} has no mirrored velocities (keyword noslip viscous)", fixid);
  double **x = atom->x;
  double **f = atom->f;
  double **vest = atom->vest;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int iw = mask[i] & wallbit;
    const int itype = type[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jw = mask[j] & wallbit;
      if ((iw != 0) == (jw != 0)) continue;    // one wall particle and one other
      const int jtype = type[j];
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype]) continue;
      const double h = cut[itype][jtype];
      const double wfd = sph_common::lucy_wfd(sqrt(rsq), h, dim);
      const double mm = mass[itype] * mass[jtype];
      // velocity of i relative to j, as the base style sees it (vest) and with the wall's mirrored velocity
      const double *vi = iw ? vwall[i] : vest[i];
      const double *vj = jw ? vwall[j] : vest[j];
      const double dvm[3] = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
      const double dvb[3] = {vest[i][0] - vest[j][0], vest[i][1] - vest[j][1], vest[i][2] - vest[j][2]};
      double fx, fy, fz;
      if (model == 0) {
        // Monaghan (1992) as in sph/taitwater: Pi = -alpha (c_i + c_j) mu / (rho_i + rho_j) for approaching pairs
        const double pre = -visc[itype][jtype] * csum[itype][jtype] / (rho[i] + rho[j]) * h / (rsq + 0.01 * h * h);
        const double dm = delx * dvm[0] + dely * dvm[1] + delz * dvm[2];
        const double db = delx * dvb[0] + dely * dvb[1] + delz * dvb[2];
        const double pim = (dm < 0.0) ? pre * dm : 0.0;
        const double pib = (db < 0.0) ? pre * db : 0.0;
        const double fpair = -mm * (pim - pib) * wfd;
        fx = delx * fpair;
        fy = dely * fpair;
        fz = delz * fpair;
      } else {
        // Morris et al. (1997) as in sph/taitwater/morris: f_i += 2 mu m_i m_j / (rho_i rho_j) wfd (v_i - v_j)
        const double fvisc = 2.0 * visc[itype][jtype] / (rho[i] * rho[j]) * mm * wfd;
        fx = (dvm[0] - dvb[0]) * fvisc;
        fy = (dvm[1] - dvb[1]) * fvisc;
        fz = (dvm[2] - dvb[2]) * fvisc;
      }
      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
      }
    }
  }
}

void PairSPHNoslip::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(visc, n + 1, n + 1, "pair:visc");
  memory->create(csum, n + 1, n + 1, "pair:csum");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) cut[i][j] = visc[i][j] = csum[i][j] = 0.0;
}

/* ----------------------------------------------------------------------
   pair_style sph/noslip fixID artificial|morris
------------------------------------------------------------------------- */

void PairSPHNoslip::settings(int narg, char **arg)
{
  if (narg != 2) error->all(FLERR, "Illegal pair_style sph/noslip command: sph/noslip fixID artificial|morris");
  fixid = arg[0];
  if (strcmp(arg[1], "artificial") == 0)
    model = 0;
  else if (strcmp(arg[1], "morris") == 0)
    model = 1;
  else
    error->all(FLERR, "Illegal pair_style sph/noslip command: viscosity model {} (expected artificial or morris)",
               arg[1]);
}

/* ----------------------------------------------------------------------
   pair_coeff I J alpha c0 h     (artificial: as sph/taitwater's alpha, c0 of both types)
   pair_coeff I J mu h           (morris: dynamic viscosity [Pa s])
------------------------------------------------------------------------- */

void PairSPHNoslip::coeff(int narg, char **arg)
{
  const int need = (model == 0) ? 5 : 4;
  if (narg != need)
    error->all(FLERR, "Incorrect args for pair_style sph/noslip coefficients: I J {}",
               model == 0 ? "alpha c0 h" : "mu h");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double v_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c_one = (model == 0) ? utils::numeric(FLERR, arg[3], false, lmp) : 0.0;
  const double cut_one = utils::numeric(FLERR, arg[need - 1], false, lmp);
  if (v_one < 0.0 || cut_one <= 0.0 || (model == 0 && c_one <= 0.0))
    error->all(FLERR, "Incorrect args for pair_style sph/noslip coefficients: need viscosity >= 0, c0 > 0, h > 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      cut[i][j] = cut_one;
      visc[i][j] = v_one;
      csum[i][j] = 2.0 * c_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairSPHNoslip::init_style()
{
  // the fix may be defined after the pair style (commands such as balance call init before it exists):
  // it is required from the first compute on
  wallfix = modify->get_fix_by_id(fixid);
  if (wallfix && strcmp(wallfix->style, "sph/moving") != 0)
    error->all(FLERR, "Pair sph/noslip: fix {} is not fix sph/moving", fixid);
  wallbit = wallfix ? wallfix->groupbit : 0;
  neighbor->add_request(this);
}

double PairSPHNoslip::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/noslip coeffs are not set");
  cut[j][i] = cut[i][j];
  visc[j][i] = visc[i][j];
  csum[j][i] = csum[i][j];
  return cut[i][j];
}
