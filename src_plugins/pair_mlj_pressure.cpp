/* ----------------------------------------------------------------------
   lmpsed plugin: pair style mlj/pressure

   The MLJ fluid-grain law of pair style mlj (Vetsch 2012, 4.116 / 8.21 /
   8.23), with the stiffness of every fluid-grain pair computed at every
   step from the fluid particle's own Tait pressure instead of a fixed
   reference force (the coupling proposed in section 5.5):
     p_f   = B ((rho_f / rho0)^7 - 1),  B = c0^2 rho0 / 7
     F_ref = max(p_f ds^(dim-1), F_min)
     k     = F_ref / f1(d_weq),  d_weq = psi_eq d_w0,  f1 = the law with k = 1
           = F_ref ((d_w0 + r_s) / (d_w0 (1 - psi_eq)))^4   for D_w = d_w0 (8.28/5.1)
   so that the law gives exactly F_ref when the fluid particle sits at d_weq,
   at any depth. The same force (with the opposite sign) acts on both
   partners (Newton's third law); the force is not conservative (k depends
   on rho), the tallied energy is the MLJ energy with the current k.
   Friction (4.133) and normal damping (4.49) as in pair style mlj.
------------------------------------------------------------------------- */

#include "pair_mlj_pressure.h"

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

PairMLJPressure::PairMLJPressure(LAMMPS *lmp) : PairMLJ(lmp)
{
  psieq = area = rho0 = taitB = fmin = hlevel = hgrav = nullptr;
  haxis = nullptr;
  allocated_p = 0;
}

PairMLJPressure::~PairMLJPressure()
{
  if (allocated_p) {
    memory->destroy(psieq);
    memory->destroy(area);
    memory->destroy(rho0);
    memory->destroy(taitB);
    memory->destroy(fmin);
    memory->destroy(hlevel);
    memory->destroy(hgrav);
    memory->destroy(haxis);
  }
}

void PairMLJPressure::allocate_p()
{
  if (!allocated) allocate();
  allocated_p = 1;
  const int n = atom->ntypes + 1;
  memory->create(psieq, n, n, "pair:psi_eq");
  memory->create(area, n, n, "pair:area");
  memory->create(rho0, n, n, "pair:rho0");
  memory->create(taitB, n, n, "pair:taitB");
  memory->create(fmin, n, n, "pair:fmin");
  memory->create(hlevel, n, n, "pair:hlevel");
  memory->create(hgrav, n, n, "pair:hgrav");
  memory->create(haxis, n, n, "pair:haxis");
}

double PairMLJPressure::tait_pressure(double rho, double r0, double B)
{
  const double x = rho / r0;
  const double x2 = x * x;
  return B * (x2 * x2 * x2 * x - 1.0);
}

double PairMLJPressure::reference_force(int itype, int jtype, double rho, const double *xf) const
{
  const double p = (hgrav[itype][jtype] > 0.0)
      ? rho0[itype][jtype] * hgrav[itype][jtype] * (hlevel[itype][jtype] - xf[haxis[itype][jtype]])
      : tait_pressure(rho, rho0[itype][jtype], taitB[itype][jtype]);
  const double F = p * area[itype][jtype];
  return F > fmin[itype][jtype] ? F : fmin[itype][jtype];
}

void PairMLJPressure::fluid_state(int i, int j, double &rhof, double *xf) const
{
  const double *radius = atom->radius;
  double **x = atom->x;
  const double *rho = atom->rho;
  if (radius[i] == radius[j]) {
    rhof = 0.5 * (rho[i] + rho[j]);
    for (int d = 0; d < 3; d++) xf[d] = 0.5 * (x[i][d] + x[j][d]);
    return;
  }
  const int fl = (radius[i] < radius[j]) ? i : j;
  rhof = rho[fl];
  for (int d = 0; d < 3; d++) xf[d] = x[fl][d];
}

double PairMLJPressure::stiffness(int itype, int jtype, double rs, double fref) const
{
  const double R = dcut[itype][jtype] + rs;
  const double r0 = d0[itype][jtype] + rs;
  const double xeq = psieq[itype][jtype] * d0[itype][jtype] + rs;
  return fref / mlj_force(xeq, R, r0, 1.0) * kscale[itype][jtype];
}

double PairMLJPressure::stiffness_of(int i, int j, int itype, int jtype, double rs)
{
  // the fluid partner is the one with the smaller radius; equal radii: the mean (symmetric in i, j)
  double rhof, xf[3];
  fluid_state(i, j, rhof, xf);
  return stiffness(itype, jtype, rs, reference_force(itype, jtype, rhof, xf));
}

void PairMLJPressure::settings(int narg, char ** /*arg*/)
{
  if (narg != 0) error->all(FLERR, "Illegal pair_style mlj/pressure command: no arguments expected");
}

/* pair_coeff I J psi_eq d_w0 D_w ds dim_exponent rho0 c0 [friction mu_v eta] [damping d] [floor F_min]
   [source tait | source hydrostatic axis level g] */
void PairMLJPressure::coeff(int narg, char **arg)
{
  if (narg < 9)
    error->all(FLERR, "Incorrect args for pair_coeff mlj/pressure: I J psi_eq d_w0 D_w ds dim_exponent rho0 c0 "
                      "[friction mu_v eta] [damping d] [floor F_min] [source tait|hydrostatic axis level g]");
  if (!allocated_p) allocate_p();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const double psi_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double d0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double dc_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double ds_one = utils::numeric(FLERR, arg[5], false, lmp);
  const double ex_one = utils::numeric(FLERR, arg[6], false, lmp);
  const double rho0_one = utils::numeric(FLERR, arg[7], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[8], false, lmp);
  if (psi_one <= 0.0 || psi_one >= 1.0) error->all(FLERR, "pair_coeff mlj/pressure: psi_eq must be in (0, 1)");
  if (d0_one <= 0.0) error->all(FLERR, "pair_coeff mlj/pressure: d_w0 must be > 0");
  if (dc_one < d0_one) error->all(FLERR, "pair_coeff mlj/pressure: D_w must be >= d_w0");
  if (ds_one <= 0.0) error->all(FLERR, "pair_coeff mlj/pressure: ds must be > 0");
  if (ex_one < 0.0) error->all(FLERR, "pair_coeff mlj/pressure: dim_exponent must be >= 0");
  if (rho0_one <= 0.0 || c0_one <= 0.0) error->all(FLERR, "pair_coeff mlj/pressure: rho0 and c0 must be > 0");

  double mu_one = 0.0, eta_one = 0.0, damp_one = 0.0, fmin_one = 0.0, lev_one = 0.0, g_one = 0.0;
  int ax_one = 2;
  int iarg = 9;
  while (iarg < narg) {
    const int next = contact_keyword(iarg, narg, arg, "mlj/pressure", mu_one, eta_one, damp_one);
    if (next > iarg) {
      iarg = next;
    } else if (strcmp(arg[iarg], "source") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "pair_coeff mlj/pressure: source needs tait or hydrostatic axis level g");
      if (strcmp(arg[iarg + 1], "tait") == 0) {
        g_one = 0.0;
        iarg += 2;
      } else if (strcmp(arg[iarg + 1], "hydrostatic") == 0) {
        if (iarg + 5 > narg) error->all(FLERR, "pair_coeff mlj/pressure: source hydrostatic needs axis level g");
        const char *ax = arg[iarg + 2];
        if (strcmp(ax, "x") == 0) ax_one = 0;
        else if (strcmp(ax, "y") == 0) ax_one = 1;
        else if (strcmp(ax, "z") == 0) ax_one = 2;
        else error->all(FLERR, "pair_coeff mlj/pressure: source hydrostatic axis must be x, y or z");
        lev_one = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        g_one = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
        if (g_one <= 0.0) error->all(FLERR, "pair_coeff mlj/pressure: source hydrostatic g must be > 0");
        iarg += 5;
      } else
        error->all(FLERR, "pair_coeff mlj/pressure: source must be tait or hydrostatic");
    } else if (strcmp(arg[iarg], "floor") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "pair_coeff mlj/pressure: floor needs F_min");
      fmin_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (fmin_one < 0.0) error->all(FLERR, "pair_coeff mlj/pressure: floor must be >= 0");
      iarg += 2;
    } else
      error->all(FLERR, "pair_coeff mlj/pressure: unknown keyword {}", arg[iarg]);
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kstiff[i][j] = 0.0;    // not used: k follows the pressure
      d0[i][j] = d0_one;
      dcut[i][j] = dc_one;
      muv[i][j] = mu_one;
      eta[i][j] = eta_one;
      damp[i][j] = damp_one;
      kscale[i][j] = 1.0;
      psieq[i][j] = psi_one;
      area[i][j] = pow(ds_one, ex_one);
      rho0[i][j] = rho0_one;
      taitB[i][j] = c0_one * c0_one * rho0_one / 7.0;
      fmin[i][j] = fmin_one;
      hlevel[i][j] = lev_one;
      hgrav[i][j] = g_one;
      haxis[i][j] = ax_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairMLJPressure::init_style()
{
  if (!atom->rho_flag) error->all(FLERR, "Pair mlj/pressure requires per-atom rho (atom style hybrid sphere sph)");
  PairMLJ::init_style();
}

double PairMLJPressure::init_one(int i, int j)
{
  const double cut = PairMLJ::init_one(i, j);
  psieq[j][i] = psieq[i][j];
  area[j][i] = area[i][j];
  rho0[j][i] = rho0[i][j];
  taitB[j][i] = taitB[i][j];
  fmin[j][i] = fmin[i][j];
  hlevel[j][i] = hlevel[i][j];
  hgrav[j][i] = hgrav[i][j];
  haxis[j][i] = haxis[i][j];
  return cut;
}

double PairMLJPressure::single(int i, int j, int itype, int jtype, double rsq, double, double, double &fforce)
{
  const double r = sqrt(rsq);
  const double rs = atom->radius[i] + atom->radius[j];
  const double R = dcut[itype][jtype] + rs;
  const double r0 = d0[itype][jtype] + rs;
  double rhof, xf[3];
  fluid_state(i, j, rhof, xf);
  const double k = stiffness(itype, jtype, rs, reference_force(itype, jtype, rhof, xf));
  fforce = (r > 0.0 && r < R) ? mlj_force(r, R, r0, k) / r : 0.0;
  return mlj_energy(r, R, r0, k);
}

void *PairMLJPressure::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "psi_eq") == 0) return (void *) psieq;
  if (strcmp(str, "area") == 0) return (void *) area;
  if (strcmp(str, "rho0") == 0) return (void *) rho0;
  if (strcmp(str, "tait_B") == 0) return (void *) taitB;
  if (strcmp(str, "F_min") == 0) return (void *) fmin;
  return PairMLJ::extract(str, dim);
}
