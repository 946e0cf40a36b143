/* ----------------------------------------------------------------------
   lmpsed plugin: fix wall/mlj

   Fluid-wall interaction of Vetsch (2012), section 4.4, with the wall given
   by a LAMMPS region (plane, block, cylinder, prism, union, intersect, ...).
   The wall distance and normal of each particle are the region's own,
   region->surface() / region->contact[], as in fix wall/region; several
   contacts (corners) each add their force.
     law mlj   k d_w0 D_w            MLJ wall force (4.118), repulsive-only
                                     (4.120) when D_w = d_w0; energy
                                     V = int_delta^D_w F (consistent with 4.119)
     law kgrad m_w rho_f rho_w h c_s kernel-gradient force (4.130-4.131)
     law kpress rho0 c0 H ds m_w rows gx gy gz zs
                                     SPH pressure force (and continuity term)
                                     of `rows` rows of boundary particles at
                                     spacing ds behind the wall (the first at
                                     ds/2), each row smeared over its plane,
                                     the rows at the hydrostatic pressure of
                                     water up to the level zs (along -g):
                                     conservative, energy = the rows' part
     friction mu_v eta               viscous friction (4.133) at the contact
     damping d                       normal damping (4.49)
   delta = (distance of the particle centre from the wall) - radius; fluid
   particles carry radius 0, so delta is the wall distance delta_w.
   The wall is at rest (its velocity is not used for friction/damping).
------------------------------------------------------------------------- */

#include "fix_wall_mlj.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "pair_mlj.h"
#include "region.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
static constexpr double MY_PI = 3.14159265358979323846;

FixWallMLJ::FixWallMLJ(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), idregion(nullptr), region(nullptr)
{
  const char *usage =
      "fix ID group wall/mlj REGION law mlj k d_w0 D_w | law kgrad m_w rho_f rho_w h c_s | "
      "law kpress rho0 c0 H ds m_w rows gx gy gz zs "
      "[friction mu_v eta] [damping d] [outside error|ignore]";
  if (narg < 5) error->all(FLERR, "Illegal fix wall/mlj command: {}", usage);

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 8;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  virial_global_flag = virial_peratom_flag = 1;
  dynamic_group_allow = 1;

  region = domain->get_region_by_id(arg[3]);
  if (!region) error->all(FLERR, "Region {} for fix wall/mlj does not exist", arg[3]);
  idregion = utils::strdup(arg[3]);

  kstiff = d0 = dcut = 0.0;
  m_w = rho_f = rho_w = hsm = c_s = kgA = 0.0;
  kp_rho0 = kp_B = kp_H = kp_ds = kp_mw = 0.0;
  kp_g[0] = kp_g[1] = kp_g[2] = 0.0;
  kp_rows = 0;
  muv = eta = damp = 0.0;
  outside_error = 1;
  law = -1;

  int iarg = 4;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "law") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Illegal fix wall/mlj law: {}", usage);
      if (strcmp(arg[iarg + 1], "mlj") == 0) {
        if (iarg + 5 > narg) error->all(FLERR, "fix wall/mlj law mlj needs k d_w0 D_w");
        law = MLJ;
        kstiff = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        d0 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        dcut = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
        if (kstiff < 0.0) error->all(FLERR, "fix wall/mlj: k must be >= 0");
        if (d0 <= 0.0) error->all(FLERR, "fix wall/mlj: d_w0 must be > 0");
        if (dcut < d0) error->all(FLERR, "fix wall/mlj: D_w must be >= d_w0");
        cutoff = dcut;
        iarg += 5;
      } else if (strcmp(arg[iarg + 1], "kgrad") == 0) {
        if (iarg + 7 > narg) error->all(FLERR, "fix wall/mlj law kgrad needs m_w rho_f rho_w h c_s");
        law = KGRAD;
        m_w = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        rho_f = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        rho_w = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
        hsm = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
        c_s = utils::numeric(FLERR, arg[iarg + 6], false, lmp);
        if (m_w <= 0.0 || rho_f <= 0.0 || rho_w <= 0.0 || hsm <= 0.0 || c_s <= 0.0)
          error->all(FLERR, "fix wall/mlj: law kgrad parameters must be > 0");
        const double alpha = rho_f / rho_w;    // alpha_g of (4.130)
        kgA = alpha / (1.0 + alpha) * m_w * 0.02 * c_s * c_s;
        cutoff = 2.0 * hsm;
        iarg += 7;
      } else if (strcmp(arg[iarg + 1], "kpress") == 0) {
        if (iarg + 12 > narg)
          error->all(FLERR, "fix wall/mlj law kpress needs rho0 c0 H ds m_w rows gx gy gz zs");
        law = KPRESS;
        kp_rho0 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        const double c0 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        kp_H = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
        kp_ds = utils::numeric(FLERR, arg[iarg + 5], false, lmp);
        kp_mw = utils::numeric(FLERR, arg[iarg + 6], false, lmp);
        kp_rows = utils::inumeric(FLERR, arg[iarg + 7], false, lmp);
        for (int k = 0; k < 3; k++) kp_g[k] = utils::numeric(FLERR, arg[iarg + 8 + k], false, lmp);
        kp_zs = utils::numeric(FLERR, arg[iarg + 11], false, lmp);
        kp_gmag = sqrt(kp_g[0] * kp_g[0] + kp_g[1] * kp_g[1] + kp_g[2] * kp_g[2]);
        for (int k = 0; k < 3; k++) kp_up[k] = kp_gmag > 0.0 ? -kp_g[k] / kp_gmag : 0.0;
        if (kp_rho0 <= 0.0 || c0 <= 0.0 || kp_H <= 0.0 || kp_ds <= 0.0 || kp_mw <= 0.0 || kp_rows < 1)
          error->all(FLERR, "fix wall/mlj: law kpress parameters must be > 0");
        kp_B = c0 * c0 * kp_rho0 / 7.0;    // Tait B of sph/taitwater (gamma = 7)
        cutoff = kp_H - 0.5 * kp_ds;       // the first row lies ds/2 behind the wall
        if (cutoff <= 0.0) error->all(FLERR, "fix wall/mlj: law kpress needs H > ds/2");
        iarg += 12;
      } else
        error->all(FLERR, "fix wall/mlj: unknown law {}", arg[iarg + 1]);
    } else if (strcmp(arg[iarg], "friction") == 0) {
      if (iarg + 3 > narg) error->all(FLERR, "fix wall/mlj: friction needs mu_v eta");
      muv = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      eta = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      if (muv < 0.0 || eta < 0.0) error->all(FLERR, "fix wall/mlj: mu_v and eta must be >= 0");
      iarg += 3;
    } else if (strcmp(arg[iarg], "damping") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "fix wall/mlj: damping needs a coefficient");
      damp = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (damp < 0.0) error->all(FLERR, "fix wall/mlj: damping must be >= 0");
      iarg += 2;
    } else if (strcmp(arg[iarg], "outside") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "fix wall/mlj: outside needs error or ignore");
      if (strcmp(arg[iarg + 1], "error") == 0)
        outside_error = 1;
      else if (strcmp(arg[iarg + 1], "ignore") == 0)
        outside_error = 0;
      else
        error->all(FLERR, "fix wall/mlj: outside needs error or ignore");
      iarg += 2;
    } else
      error->all(FLERR, "Illegal fix wall/mlj keyword {}: {}", arg[iarg], usage);
  }
  if (law < 0) error->all(FLERR, "fix wall/mlj needs a law: {}", usage);
  if (law == KPRESS) {
    // omega(s) = int_s^H |omega'| ds', trapezoidal rule on the closed-form omega' (sub-steps per table interval)
    const int dim = domain->dimension, sub = 8;
    kp_omega[KP_NTAB] = 0.0;
    const double hs = kp_H / KP_NTAB / sub;
    for (int i = KP_NTAB - 1; i >= 0; i--) {
      double acc = 0.0;
      for (int j = 0; j < sub; j++) {
        const double s0 = kp_H * i / KP_NTAB + j * hs;
        acc += 0.5 * hs * (-lucy_plane_dgrad(s0, kp_H, dim) - lucy_plane_dgrad(s0 + hs, kp_H, dim));
      }
      kp_omega[i] = kp_omega[i + 1] + acc;
    }
  }

  eflag = 0;
  for (int m = 0; m < 9; m++) ewall[m] = ewall_all[m] = 0.0;
}

FixWallMLJ::~FixWallMLJ()
{
  delete[] idregion;
}

int FixWallMLJ::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

void FixWallMLJ::init()
{
  region = domain->get_region_by_id(idregion);
  if (!region) error->all(FLERR, "Region {} for fix wall/mlj does not exist", idregion);
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix wall/mlj does not support run_style respa");
  if ((muv > 0.0 || damp > 0.0) && !atom->v) error->all(FLERR, "fix wall/mlj needs velocities");
  if (law == KPRESS && (!atom->rho_flag || !atom->drho || !atom->vest))
    error->all(FLERR, "fix wall/mlj law kpress needs an SPH atom style (rho, drho, vest)");
}

void FixWallMLJ::setup(int vflag)
{
  post_force(vflag);
}

void FixWallMLJ::min_setup(int vflag)
{
  post_force(vflag);
}

void FixWallMLJ::min_post_force(int vflag)
{
  post_force(vflag);
}

/* Gamma_g of (4.131) times delta / beta_k' : the shape function g(q) */
static inline double kgrad_shape(double q)
{
  if (q <= 2.0 / 3.0) return 2.0 / 3.0;
  if (q <= 1.0) return 2.0 * q - 1.5 * q * q;
  if (q < 2.0) return 0.5 * (2.0 - q) * (2.0 - q);
  return 0.0;
}

double FixWallMLJ::kgrad_force(double delta, double h, double A)
{
  if (delta <= 0.0) return 0.0;
  return A * kgrad_shape(delta / h) / delta;
}

/* G(q) = int_q^2 g(s)/s ds, so that V(delta) = A G(delta/h) and F = -dV/ddelta */
double FixWallMLJ::kgrad_energy(double delta, double h, double A)
{
  if (delta <= 0.0) return 0.0;
  const double q = delta / h;
  const double ln2 = log(2.0);
  double G;
  if (q >= 2.0)
    G = 0.0;
  else if (q >= 1.0)
    G = 2.0 * ln2 - 3.0 - 2.0 * log(q) + 2.0 * q - 0.25 * q * q;
  else if (q > 2.0 / 3.0)
    G = 2.0 * ln2 - 2.0 * q + 0.75 * q * q;
  else
    G = 2.0 * ln2 - 1.0 + (2.0 / 3.0) * (log(2.0 / 3.0) - log(q));
  return A * G;
}

/* d omega/ds, omega(s) = integral of the Lucy kernel W = C/H^d (1+3q)(1-q)^3 (q = r/H, support H, the kernel of
   LAMMPS' SPH package) over a plane (dim 3) or a line (dim 2) at distance s from the particle.
   dim 3: omega = 2 pi int_s^H W r dr, so omega' = -2 pi s W(s).
   dim 2: omega = int W(sqrt(x^2+s^2)) dx, omega' = s int W'(r)/r dx with W'/r = -12 C/H^4 (1 - r/H)^2,
   integrated in closed form over |x| < a = sqrt(H^2 - s^2). */
double FixWallMLJ::lucy_plane_dgrad(double s, double H, int dim)
{
  if (s >= H) return 0.0;
  if (s <= 0.0) return 0.0;
  const double q = s / H;
  if (dim == 3) {
    const double C = 105.0 / (16.0 * MY_PI);
    const double W = C / (H * H * H) * (1.0 + 3.0 * q) * (1.0 - q) * (1.0 - q) * (1.0 - q);
    return -2.0 * MY_PI * s * W;
  }
  const double C = 5.0 / MY_PI;
  const double a = sqrt(H * H - s * s);
  const double I = -(s * s / H) * log((a + H) / s) + (s * s * a + a * a * a / 3.0) / (H * H);
  return -24.0 * C * s / (H * H * H * H) * I;
}

double FixWallMLJ::kpress_omega(double s) const
{
  if (s >= kp_H) return 0.0;
  if (s <= 0.0) return kp_omega[0];
  const double u = s / kp_H * KP_NTAB;
  const int i = (int) u;
  if (i >= KP_NTAB) return 0.0;
  const double t = u - i;
  return (1.0 - t) * kp_omega[i] + t * kp_omega[i + 1];
}

void FixWallMLJ::post_force(int vflag)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int sphere = (radius && omega && torque) ? 1 : 0;
  double *rho = atom->rho;
  double *drho = atom->drho;
  double **vest = atom->vest;
  int *type = atom->type;
  double *mass = atom->mass;
  double *rmass = atom->rmass;
  const int dim = domain->dimension;
  // law kpress: boundary-particle mass per area of a row (per length in 2D)
  const double kp_K = (law == KPRESS) ? kp_mw / (dim == 3 ? kp_ds * kp_ds : kp_ds) : 0.0;

  region->prematch();
  v_init(vflag);
  eflag = 0;
  for (int m = 0; m < 9; m++) ewall[m] = 0.0;
  int noutside = 0;
  double vir[6];

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (!region->match(x[i][0], x[i][1], x[i][2])) {
      noutside++;
      continue;
    }
    const double rad = sphere ? radius[i] : 0.0;
    const int n = region->surface(x[i][0], x[i][1], x[i][2], cutoff + rad);
    for (int m = 0; m < n; m++) {
      const double r = region->contact[m].r;
      if (r <= 0.0) {    // on the surface: no normal
        noutside++;
        continue;
      }
      const double delta = r - rad;
      if (delta >= cutoff) continue;
      const double rinv = 1.0 / r;
      const double nx = region->contact[m].delx * rinv;
      const double ny = region->contact[m].dely * rinv;
      const double nz = region->contact[m].delz * rinv;

      double fn, eng;
      if (law == MLJ) {
        // (4.118) in x = delta: R = D_w, r0 = d_w0 (no sphere radius)
        fn = PairMLJ::mlj_force(delta, dcut, d0, kstiff);
        eng = PairMLJ::mlj_energy(delta, dcut, d0, kstiff);
      } else if (law == KPRESS) {
        if (delta <= 0.0) {
          noutside++;
          continue;
        }
        // rows of boundary particles (mass m_w, spacing ds) at s_k = delta + (k + 1/2) ds behind the particle, each
        // smeared over its plane: sum_j m_j grad_i W_ij = K omega'(s_k) n per row (omega' <= 0), K = m_w / ds^(d-1).
        // The rows are boundary particles at rest at the hydrostatic pressure of their depth below the level zs,
        // p_k = rho0 |g| (zs - z_k), rho_k from the Tait EOS (as the particle bottom's initial densities), fixed.
        // As in sph/taitwater, F = m_i K sum_k (p_i/rho_i^2 + p_k/rho_k^2) |omega'(s_k)| n, and the rows' continuity
        // term drho_i/dt += K sum_k |omega'(s_k)| (-vest_i . n). The p_i part and the continuity term exchange
        // energy with the particle's Tait energy exactly; the p_k part is -dV/ddelta of
        // V = m_i K sum_k (p_k/rho_k^2) omega(s_k) (the rows fixed), the fix's energy.
        const double mi = mass ? mass[type[i]] : rmass[i];
        const double rhoi = rho[i];
        const double ri = rhoi / kp_rho0;
        const double pres = kp_B * (ri * ri * ri * ri * ri * ri * ri - 1.0);
        // contact point on the wall, its level along up
        const double zc = (x[i][0] - region->contact[m].delx) * kp_up[0] +
            (x[i][1] - region->contact[m].dely) * kp_up[1] + (x[i][2] - region->contact[m].delz) * kp_up[2];
        const double nup = nx * kp_up[0] + ny * kp_up[1] + nz * kp_up[2];
        double sw = 0.0, sf = 0.0, se = 0.0;
        for (int k = 0; k < kp_rows; k++) {
          const double sk = (k + 0.5) * kp_ds;       // depth of the row behind the wall
          const double s = delta + sk;
          if (s >= kp_H) break;
          const double w = -lucy_plane_dgrad(s, kp_H, dim);
          const double zk = zc - sk * nup;
          const double pk = kp_zs > zk ? kp_rho0 * kp_gmag * (kp_zs - zk) : 0.0;
          const double rhok = kp_rho0 * pow(1.0 + pk / kp_B, 1.0 / 7.0);
          sf += (pres / (rhoi * rhoi) + pk / (rhok * rhok)) * w;
          se += pk / (rhok * rhok) * kpress_omega(s);
          sw += w;
        }
        fn = mi * kp_K * sf;
        eng = mi * kp_K * se;
        drho[i] -= kp_K * sw * (vest[i][0] * nx + vest[i][1] * ny + vest[i][2] * nz);
      } else {
        if (delta <= 0.0) {
          noutside++;
          continue;
        }
        fn = kgrad_force(delta, hsm, kgA);
        eng = kgrad_energy(delta, hsm, kgA);
      }

      const double vn = v[i][0] * nx + v[i][1] * ny + v[i][2] * nz;
      const double fnormal = fn - damp * vn;
      double fx = fnormal * nx, fy = fnormal * ny, fz = fnormal * nz;
      double fsx = 0.0, fsy = 0.0, fsz = 0.0;

      if (muv > 0.0) {
        // velocity of the particle's contact point x - rad n: v - rad (omega x n)
        double vtx = v[i][0] - vn * nx;
        double vty = v[i][1] - vn * ny;
        double vtz = v[i][2] - vn * nz;
        if (sphere && rad > 0.0) {
          vtx -= rad * (omega[i][1] * nz - omega[i][2] * ny);
          vty -= rad * (omega[i][2] * nx - omega[i][0] * nz);
          vtz -= rad * (omega[i][0] * ny - omega[i][1] * nx);
        }
        const double vt = sqrt(vtx * vtx + vty * vty + vtz * vtz);
        if (vt > 0.0) {
          // (4.133): -mu_v |F_n| tanh(eta v_t) e_t
          const double ft = muv * fabs(fn) * tanh(eta * vt) / vt;
          fsx = -ft * vtx;
          fsy = -ft * vty;
          fsz = -ft * vtz;
          fx += fsx;
          fy += fsy;
          fz += fsz;
          if (sphere && rad > 0.0) {
            // torque = (-rad n) x f_s
            torque[i][0] -= rad * (ny * fsz - nz * fsy);
            torque[i][1] -= rad * (nz * fsx - nx * fsz);
            torque[i][2] -= rad * (nx * fsy - ny * fsx);
          }
        }
      }

      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      ewall[0] += eng;
      ewall[1] -= fx;
      ewall[2] -= fy;
      ewall[3] -= fz;
      ewall[4] -= fsx;
      ewall[5] -= fsy;
      ewall[6] -= fsz;
      ewall[7] += 1.0;

      if (evflag) {
        vir[0] = fx * region->contact[m].delx;
        vir[1] = fy * region->contact[m].dely;
        vir[2] = fz * region->contact[m].delz;
        // same convention as the pair styles' ev_tally_xyz: (del_a F_b) for xy, xz, yz
        vir[3] = region->contact[m].delx * fy;
        vir[4] = region->contact[m].delx * fz;
        vir[5] = region->contact[m].dely * fz;
        v_tally(i, vir);
      }
    }
  }
  ewall[8] = noutside;

  if (outside_error && noutside)
    error->one(FLERR, "{} particle(s) outside the surface of region {} used in fix wall/mlj (use 'outside ignore' to skip them)",
               noutside, idregion);
}

double FixWallMLJ::compute_scalar()
{
  if (eflag == 0) {
    MPI_Allreduce(ewall, ewall_all, 9, MPI_DOUBLE, MPI_SUM, world);
    eflag = 1;
  }
  return ewall_all[0];
}

/* 1-3 total force on the wall (minus the force on the group), 4-6 its
   friction part, 7 number of particle-wall contacts, 8 particles outside */
double FixWallMLJ::compute_vector(int n)
{
  if (eflag == 0) {
    MPI_Allreduce(ewall, ewall_all, 9, MPI_DOUBLE, MPI_SUM, world);
    eflag = 1;
  }
  return ewall_all[n + 1];
}
