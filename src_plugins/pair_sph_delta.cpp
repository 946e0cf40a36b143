/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/delta

   Density diffusion ("delta-SPH") added to the continuity equation of
   the LAMMPS SPH package, meant as an overlay to pair sph/taitwater:

     drho_i/dt += delta (h/2) c0 sum_j psi_ij . grad_i W_ij V_j ,  V_j = m_j/rho_j

   with the Lucy kernel of support h (h/2 is the smoothing length of a
   kernel with support 2 h_s, as in the delta-SPH literature) and
     molteni   psi_ij = 2 (rho_j - rho_i) r_ji / |r_ji|^2
               (Molteni & Colagrossi 2009)
     antuono   psi_ij = 2 (rho_j - rho_i) r_ji / |r_ji|^2
                        - (<grad rho>^L_i + <grad rho>^L_j)
               <grad rho>^L_i = L_i sum_j (rho_j - rho_i) grad_i W_ij V_j
               L_i = [sum_j grad_i W_ij (x) r_ji V_j]^-1
               (Antuono et al. 2010, 2012)
     fourtakas psi_ij = 2 (rho_ji - rho^H_ji) r_ji / |r_ji|^2
               rho^H_ji = rho0 [(1 + gamma g.r_ji / c0^2)^(1/gamma) - 1]
               (Fourtakas et al. 2019)
   r_ji = r_j - r_i. Nothing is added to forces or energies.
   Keyword dissipative [pair]: each pair's flux is made antisymmetric and
   dropped where it would run from the lighter to the denser particle;
   dissipative global (fourtakas): the pairs that raise the Tait elastic
   energy are scaled by one factor lambda <= 1 so that the term summed over
   all pairs never raises it. Either way the term never raises the elastic
   energy (see pair_sph_delta.md).
------------------------------------------------------------------------- */

#include "pair_sph_delta.h"
#include "sph_common.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using sph_common::lucy_wfd;

namespace {
// minimum determinant of the (dimensionless, ~identity in the bulk) renormalisation
// matrix below which the renormalised gradient is not used (isolated particles)
constexpr double DETMIN2 = 1.0e-2;
constexpr double DETMIN3 = 1.0e-3;
}    // namespace

/* ---------------------------------------------------------------------- */

PairSPHDelta::PairSPHDelta(LAMMPS *lmp) : Pair(lmp)
{
  if ((atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Pair sph/delta requires atom attributes density and velocity estimates, "
               "e.g. in atom_style sph");
  restartinfo = 0;
  single_enable = 0;
  writedata = 0;
  variant = ANTUONO;
  dissipative = 0;
  grav[0] = grav[1] = grav[2] = 0.0;
  rho0ref = 0.0;
  gamma = 7.0;
  series();
  cut = delta = csound = kfac = dcoef = agam = nullptr;
  nmax = 0;
  renorm = grad = nullptr;
  dpos = dneg = ewt = vol = nullptr;
  commstage = 0;
  lambda = 1.0;
  power_pos = power_neg = 0.0;
  comm_forward = 3;
  comm_reverse = 9;
}

/* ---------------------------------------------------------------------- */

PairSPHDelta::~PairSPHDelta()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(delta);
    memory->destroy(csound);
    memory->destroy(kfac);
    memory->destroy(dcoef);
    memory->destroy(agam);
  }
  memory->destroy(renorm);
  memory->destroy(grad);
  memory->destroy(dpos);
  memory->destroy(dneg);
  memory->destroy(ewt);
  memory->destroy(vol);
}

/* ---------------------------------------------------------------------- */

void PairSPHDelta::grow_work()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(renorm);
    memory->destroy(grad);
    memory->destroy(dpos);
    memory->destroy(dneg);
    memory->destroy(vol);
    memory->create(vol, nmax, "pair:sph/delta:vol");
    memory->create(renorm, nmax, 9, "pair:sph/delta:renorm");
    memory->create(grad, nmax, 3, "pair:sph/delta:grad");
    memory->create(dpos, nmax, "pair:sph/delta:dpos");
    memory->create(dneg, nmax, "pair:sph/delta:dneg");
    memory->create(ewt, nmax, "pair:sph/delta:ewt");
  }
}

/* ----------------------------------------------------------------------
   per type pair (from init_one, both orders): the Lucy dW/dr prefactor,
   delta h c0 / 2 and gamma / c0^2
------------------------------------------------------------------------- */

void PairSPHDelta::pair_tables(int i, int j)
{
  const int dim = domain->dimension;
  const double kl = (dim == 3) ? 25.066903536973515383 : 19.098593171027440292;
  const double h = cut[i][j], c0 = csound[i][j];
  kfac[i][j] = kfac[j][i] = (h > 0.0) ? -kl / pow(h, dim + 4) : 0.0;    // lucy_wfd = kfac (h - r)^2
  dcoef[i][j] = dcoef[j][i] = delta[i][j] * 0.5 * h * c0;
  agam[i][j] = agam[j][i] = (c0 > 0.0) ? gamma / (c0 * c0) : 0.0;
}

/* ----------------------------------------------------------------------
   per-atom volume m/rho of owned and ghost atoms (the ghosts' rho is current:
   fix sph/vestsync / comm_modify vel yes), one division per atom, not per pair
------------------------------------------------------------------------- */

void PairSPHDelta::volumes()
{
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) vol[i] = mass[type[i]] / rho[i];
}

/* ----------------------------------------------------------------------
   the renormalisation sums A_i, b_i (antuono) over the half list; the owned
   atom's sums are kept in registers, the partner's added in memory
------------------------------------------------------------------------- */

template <int RECORD> void PairSPHDelta::gradient_loop()
{
  // positions and sums as flat arrays (x[3 j + k]: one load less per access than through the row pointers)
  const double *x = atom->x ? &atom->x[0][0] : nullptr;
  double *rn = renorm ? &renorm[0][0] : nullptr;
  double *rho = atom->rho;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int *nearj = nullptr, nnear = 0;
  double *nearr = nullptr;
  if (RECORD) {
    size_t total = 0;
    for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
    if (near_j.size() < total) {
      near_j.resize(total);
      near_r.resize(total);
    }
    if (near_first.size() < (size_t) inum + 1) near_first.resize(inum + 1);
    nearj = near_j.data();
    nearr = near_r.data();
    // per i type: its support squared where it is the same for every j type of this style (the filing then
    // reads no type of j), else -1
    const int nt = atom->ntypes;
    uniform_cutsq.assign(nt + 1, -1.0);
    for (int it = 1; it <= nt; it++) {
      double c = -1.0;
      bool same = true;
      for (int jt = 1; jt <= nt; jt++) {
        if (!setflag[MIN(it, jt)][MAX(it, jt)]) continue;
        if (c < 0.0) c = cutsq[it][jt];
        else if (cutsq[it][jt] != c) same = false;
      }
      if (same) uniform_cutsq[it] = c;
    }
  }

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const double vi = vol[i];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2], rhoi = rho[i];
    const double *cutsqi = cutsq[itype];
    const double *cuti = cut[itype];
    const double *kfaci = kfac[itype];
    const double *deltai = delta[itype];
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0, a5 = 0.0, b0 = 0.0, b1 = 0.0, b2 = 0.0;
    // one pair's renormalisation sums (j within the support, r > 0)
    auto sums = [&](int j, int jtype, double delx, double dely, double delz, double r) {
      const double u = cuti[jtype] - r;
      const double wfd = kfaci[jtype] * u * u;    // lucy_wfd(r, h, dim)
      const double vj = vol[j];
      const double drho = rho[j] - rhoi;
      // A_i += V_j grad_i W (x) r_ji = -V_j wfd del (x) del (same form for j)
      const double axx = -wfd * delx * delx, ayy = -wfd * dely * dely, azz = -wfd * delz * delz;
      const double axy = -wfd * delx * dely, axz = -wfd * delx * delz, ayz = -wfd * dely * delz;
      // b_i += (rho_j - rho_i) V_j grad_i W ; b_j += (rho_i - rho_j) V_i grad_j W = drho V_i wfd del
      const double bx = drho * wfd * delx, by = drho * wfd * dely, bz = drho * wfd * delz;

      a0 += vj * axx; a1 += vj * ayy; a2 += vj * azz;
      a3 += vj * axy; a4 += vj * axz; a5 += vj * ayz;
      b0 += vj * bx;  b1 += vj * by;  b2 += vj * bz;
      if (newton_pair || j < nlocal) {
        double *rj = rn + 9 * j;
        rj[0] += vi * axx; rj[1] += vi * ayy; rj[2] += vi * azz;
        rj[3] += vi * axy; rj[4] += vi * axz; rj[5] += vi * ayz;
        rj[6] += vi * bx;  rj[7] += vi * by;  rj[8] += vi * bz;
      }
    };

    if (RECORD) {
      // first the pairs within the support filed without a branch (each one written, kept where in range:
      // a quarter of the list lies beyond, in no predictable order), then the sums over those
      const int first = nnear;
      near_first[ii] = first;
      const double cs = uniform_cutsq[itype];
      if (cs > 0.0) {
        for (int jj = 0; jj < jnum; jj++) {
          const int j = jlist[jj] & NEIGHMASK;
          const double delx = xi - x[3 * j];
          const double dely = yi - x[3 * j + 1];
          const double delz = zi - x[3 * j + 2];
          const double rsq = delx * delx + dely * dely + delz * delz;
          nearj[nnear] = j;
          nearr[nnear] = rsq;
          nnear += (rsq < cs);
        }
      } else {
        for (int jj = 0; jj < jnum; jj++) {
          const int j = jlist[jj] & NEIGHMASK;
          const double delx = xi - x[3 * j];
          const double dely = yi - x[3 * j + 1];
          const double delz = zi - x[3 * j + 2];
          const double rsq = delx * delx + dely * dely + delz * delz;
          nearj[nnear] = j;
          nearr[nnear] = rsq;
          nnear += (rsq < cutsqi[type[j]]);
        }
      }
      for (int k = first; k < nnear; k++) {
        const int j = nearj[k];
        const double rsq = nearr[k];
        const double r = sqrt(rsq);
        nearr[k] = r;
        const int jtype = type[j];
        if ((gradient_delta_pairs && deltai[jtype] == 0.0) || rsq == 0.0) continue;
        sums(j, jtype, xi - x[3 * j], yi - x[3 * j + 1], zi - x[3 * j + 2], r);
      }
    } else {
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & NEIGHMASK;
        const int jtype = type[j];
        if (gradient_delta_pairs && deltai[jtype] == 0.0) continue;
        const double delx = xi - x[3 * j];
        const double dely = yi - x[3 * j + 1];
        const double delz = zi - x[3 * j + 2];
        const double rsq = delx * delx + dely * dely + delz * delz;
        if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;
        sums(j, jtype, delx, dely, delz, sqrt(rsq));
      }
    }
    double *ri = rn + 9 * i;
    ri[0] += a0; ri[1] += a1; ri[2] += a2;
    ri[3] += a3; ri[4] += a4; ri[5] += a5;
    ri[6] += b0; ri[7] += b1; ri[8] += b2;
  }
  if (RECORD) near_first[inum] = nnear;
}

/* ----------------------------------------------------------------------
   the diffusion term without the dissipative limiter (the common case),
   the owned atom's sum kept in a register
------------------------------------------------------------------------- */

template <int VARIANT> void PairSPHDelta::diffusion_loop()
{
  double **x = atom->x;
  double *rho = atom->rho;
  double *drho = atom->drho;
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
    const double vi = vol[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], rhoi = rho[i];
    const double *gi = (VARIANT == ANTUONO) ? grad[i] : nullptr;
    const double *cutsqi = cutsq[itype];
    const double *cuti = cut[itype];
    const double *deltai = delta[itype];
    const double *kfaci = kfac[itype];
    const double *coefi = dcoef[itype];
    const double *agami = agam[itype];
    double drhoi = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      if (deltai[jtype] == 0.0) continue;
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;

      const double u = cuti[jtype] - sqrt(rsq);
      const double wfd = kfaci[jtype] * u * u;    // lucy_wfd(r, h, dim)
      const double coef = coefi[jtype];
      const double drhoij = rho[j] - rhoi;
      double si, sj;
      if (VARIANT == ANTUONO) {
        antuono_flux(wfd, drhoij, delx, dely, delz, gi, grad[j], si, sj);
      } else {
        single_pass_flux<VARIANT>(wfd, drhoij, delx, dely, delz, agami[jtype], si, sj);
      }
      drhoi += coef * vol[j] * si;
      if (newton_pair || j < nlocal) drho[j] += coef * vi * sj;
    }
    drho[i] += drhoi;
  }
}

/* ----------------------------------------------------------------------
   first pass (antuono): renormalised density gradient of every owned atom,
   then forward communication to the ghosts
------------------------------------------------------------------------- */

void PairSPHDelta::gradient_pass()
{
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  grow_work();
  if (nall > 0) memset(&renorm[0][0], 0, sizeof(double) * 9 * nall);
  volumes();
  if (record_pairs) gradient_loop<1>();
  else gradient_loop<0>();

  if (newton_pair) comm->reverse_comm(this);

  for (int i = 0; i < nlocal; i++) {
    const double *a = renorm[i];
    double *g = grad[i];
    g[0] = g[1] = g[2] = 0.0;
    if (dim == 2) {
      const double det = a[0] * a[1] - a[3] * a[3];
      if (det > DETMIN2) {
        g[0] = (a[1] * a[6] - a[3] * a[7]) / det;
        g[1] = (a[0] * a[7] - a[3] * a[6]) / det;
      }
    } else {
      const double c00 = a[1] * a[2] - a[5] * a[5];
      const double c01 = a[4] * a[5] - a[3] * a[2];
      const double c02 = a[3] * a[5] - a[4] * a[1];
      const double det = a[0] * c00 + a[3] * c01 + a[4] * c02;
      if (det > DETMIN3) {
        const double c11 = a[0] * a[2] - a[4] * a[4];
        const double c12 = a[3] * a[4] - a[0] * a[5];
        const double c22 = a[0] * a[1] - a[3] * a[3];
        g[0] = (c00 * a[6] + c01 * a[7] + c02 * a[8]) / det;
        g[1] = (c01 * a[6] + c11 * a[7] + c12 * a[8]) / det;
        g[2] = (c02 * a[6] + c12 * a[7] + c22 * a[8]) / det;
      }
    }
  }

  comm->forward_comm(this);
}

/* ---------------------------------------------------------------------- */

void PairSPHDelta::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  if (variant == ANTUONO) gradient_pass();
  if (dissipative == GLOBAL) {
    global_loop();
    return;
  }
  if (dissipative == 0) {
    if (variant != ANTUONO) {
      grow_work();
      volumes();
    }
    if (variant == ANTUONO) diffusion_loop<ANTUONO>();
    else if (variant == MOLTENI) diffusion_loop<MOLTENI>();
    else diffusion_loop<FOURTAKAS>();
    return;
  }

  double **x = atom->x;
  double *rho = atom->rho;
  double *drho = atom->drho;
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
    const double vi = mass[itype] / rho[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      if (delta[itype][jtype] == 0.0) continue;
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype] || rsq == 0.0) continue;

      const double h = cut[itype][jtype];
      const double c0 = csound[itype][jtype];
      const double wfd = lucy_wfd(sqrt(rsq), h, dim);
      const double coef = delta[itype][jtype] * 0.5 * h * c0;
      const double vj = mass[jtype] / rho[j];
      const double drhoij = rho[j] - rho[i];

      // psi_ij . grad_i W_ij, and psi_ji . grad_j W_ji for the partner
      double si, sj;
      if (variant == MOLTENI) {
        si = -2.0 * wfd * drhoij;
        sj = -si;
      } else if (variant == ANTUONO) {
        const double gsum = (grad[i][0] + grad[j][0]) * delx + (grad[i][1] + grad[j][1]) * dely +
            (grad[i][2] + grad[j][2]) * delz;
        si = wfd * (-2.0 * drhoij - gsum);
        sj = -si;
      } else {
        // g . r_ji, r_ji = -del
        const double gdot = -(grav[0] * delx + grav[1] * dely + grav[2] * delz);
        const double arg = gamma * gdot / (c0 * c0);
        const double rhoh_ji = rho0ref * (pow(1.0 + arg, 1.0 / gamma) - 1.0);
        const double rhoh_ij = rho0ref * (pow(1.0 - arg, 1.0 / gamma) - 1.0);
        si = -2.0 * wfd * (drhoij - rhoh_ji);
        sj = -2.0 * wfd * (-drhoij - rhoh_ij);
      }

      if (dissipative == PAIRWISE) {
        // one antisymmetric flux per pair, kept only where it runs from the denser to the
        // lighter particle: then every pair's change of the Tait elastic energy,
        // coef m_i m_j s (p_i/rho_i - p_j/rho_j) / (rho_i rho_j), is <= 0 (p/rho rises with rho)
        double s = 0.5 * (si - sj);
        if (s * drhoij <= 0.0) s = 0.0;
        si = s;
        sj = -s;
      }

      drho[i] += coef * vj * si;
      if (newton_pair || j < nlocal) drho[j] += coef * vi * sj;
    }
  }
}

/* ----------------------------------------------------------------------
   dissipative global (fourtakas): the pair loop of diffusion_loop<FOURTAKAS>
   (its per-type tables and volumes), each pair's rate of change of the Tait
   elastic energy sum_k m_k e(rho_k), de/drho = p/rho^2, from the per-atom
   weight m p / (rho^2 c0^2) times the pair's c0^2; the energy-raising pairs
   collected apart and scaled by lambda (limit_finish)
------------------------------------------------------------------------- */

void PairSPHDelta::global_loop()
{
  double **x = atom->x;
  double *rho = atom->rho;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  grow_work();
  volumes();
  limit_weights();
  double ppos = 0.0, pneg = 0.0;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const double vi = vol[i], ewi = ewt[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], rhoi = rho[i];
    const double *cutsqi = cutsq[itype];
    const double *cuti = cut[itype];
    const double *deltai = delta[itype];
    const double *kfaci = kfac[itype];
    const double *coefi = dcoef[itype];
    const double *agami = agam[itype];
    const double *csi = csound[itype];
    double posi = 0.0, negi = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      if (deltai[jtype] == 0.0) continue;
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsqi[jtype] || rsq == 0.0) continue;

      const double u = cuti[jtype] - sqrt(rsq);
      const double wfd = kfaci[jtype] * u * u;    // lucy_wfd(r, h, dim)
      double si, sj;
      single_pass_flux<FOURTAKAS>(wfd, rho[j] - rhoi, delx, dely, delz, agami[jtype], si, sj);
      limit_pair(csi[jtype], ewi, j, coefi[jtype] * vol[j] * si, coefi[jtype] * vi * sj,
                 newton_pair || j < nlocal, ppos, pneg, posi, negi);
    }
    dpos[i] += posi;
    dneg[i] += negi;
  }

  limit_finish(ppos, pneg);
}

/* ----------------------------------------------------------------------
   GLOBAL: the per-atom weight m p / (rho^2 c0^2) of the Tait elastic
   energy (rho0ref, gamma) of owned and ghost atoms (vol set), and the two
   accumulators zeroed
------------------------------------------------------------------------- */

void PairSPHDelta::limit_weights()
{
  double *rho = atom->rho;
  const int nall = atom->nlocal + atom->nghost;
  const double b1 = rho0ref / gamma;     // Tait B / c0^2
  for (int i = 0; i < nall; i++) {
    dpos[i] = dneg[i] = 0.0;
    const double xr = rho[i] / rho0ref;
    double t;
    if (gamma == 7.0) {
      const double x3 = xr * xr * xr;
      t = x3 * x3 * xr - 1.0;
    } else {
      t = pow(xr, gamma) - 1.0;
    }
    ewt[i] = vol[i] / rho[i] * b1 * t;
  }
}

/* ----------------------------------------------------------------------
   GLOBAL: lambda = the largest factor <= 1 on the energy-raising pairs for
   which the term, summed over all pairs of all processors, does not raise
   the elastic energy: sum_neg + lambda sum_pos <= 0; then drho of the owned
   atoms (after the reverse communication of dpos, dneg)
------------------------------------------------------------------------- */

void PairSPHDelta::limit_finish(double ppos, double pneg)
{
  power_pos = ppos;
  power_neg = pneg;
  if (force->newton_pair) {
    commstage = 1;
    comm->reverse_comm(this, 2);
    commstage = 0;
  }
  double local[2] = {ppos, pneg}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, world);
  lambda = (all[0] > 0.0) ? fmin(1.0, -all[1] / all[0]) : 1.0;
  if (lambda < 0.0) lambda = 0.0;
  double *drho = atom->drho;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) drho[i] += dneg[i] + lambda * dpos[i];
}

/* ---------------------------------------------------------------------- */

void PairSPHDelta::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(delta, n + 1, n + 1, "pair:delta");
  memory->create(csound, n + 1, n + 1, "pair:csound");
  memory->create(kfac, n + 1, n + 1, "pair:kfac");
  memory->create(dcoef, n + 1, n + 1, "pair:dcoef");
  memory->create(agam, n + 1, n + 1, "pair:agam");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++)
      cut[i][j] = delta[i][j] = csound[i][j] = kfac[i][j] = dcoef[i][j] = agam[i][j] = 0.0;
}

/* ----------------------------------------------------------------------
   pair_style sph/delta [molteni | antuono | fourtakas gx gy gz rho0 [gamma]] [dissipative [pair | global]]
------------------------------------------------------------------------- */

void PairSPHDelta::settings(int narg, char **arg)
{
  variant = ANTUONO;
  dissipative = 0;
  if (narg > 0 && strcmp(arg[narg - 1], "dissipative") == 0) {
    dissipative = PAIRWISE;
    narg--;
  } else if (narg > 1 && strcmp(arg[narg - 2], "dissipative") == 0) {
    if (strcmp(arg[narg - 1], "pair") == 0) dissipative = PAIRWISE;
    else if (strcmp(arg[narg - 1], "global") == 0) dissipative = GLOBAL;
    else error->all(FLERR, "Illegal pair_style sph/delta command: dissipative pair | global");
    narg -= 2;
  }
  if (narg == 0) return;
  const std::string v = arg[0];
  if (v == "molteni") {
    variant = MOLTENI;
    if (narg != 1) error->all(FLERR, "Illegal pair_style sph/delta command: molteni takes no arguments");
  } else if (v == "antuono") {
    variant = ANTUONO;
    if (narg != 1) error->all(FLERR, "Illegal pair_style sph/delta command: antuono takes no arguments");
  } else if (v == "fourtakas") {
    variant = FOURTAKAS;
    if (narg != 5 && narg != 6)
      error->all(FLERR, "Illegal pair_style sph/delta command: fourtakas gx gy gz rho0 [gamma]");
    grav[0] = utils::numeric(FLERR, arg[1], false, lmp);
    grav[1] = utils::numeric(FLERR, arg[2], false, lmp);
    grav[2] = utils::numeric(FLERR, arg[3], false, lmp);
    rho0ref = utils::numeric(FLERR, arg[4], false, lmp);
    gamma = (narg == 6) ? utils::numeric(FLERR, arg[5], false, lmp) : 7.0;
    if (rho0ref <= 0.0 || gamma <= 0.0)
      error->all(FLERR, "Illegal pair_style sph/delta command: rho0 and gamma must be > 0");
  } else {
    error->all(FLERR, "Illegal pair_style sph/delta command: unknown variant {}", v);
  }
  if (dissipative == GLOBAL && variant != FOURTAKAS)
    error->all(FLERR, "Illegal pair_style sph/delta command: dissipative global needs the fourtakas variant "
               "(its rho0 gives the pressures)");
  series();
}

/* ----------------------------------------------------------------------
   pair_coeff I J delta h c0
------------------------------------------------------------------------- */

void PairSPHDelta::coeff(int narg, char **arg)
{
  if (narg != 5) error->all(FLERR, "Incorrect args for pair_style sph/delta coefficients: I J delta h c0");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double delta_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double cut_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[4], false, lmp);
  if (delta_one < 0.0 || cut_one <= 0.0 || c0_one <= 0.0)
    error->all(FLERR, "Incorrect args for pair_style sph/delta coefficients: need delta >= 0, h > 0, c0 > 0");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      delta[i][j] = delta_one;
      cut[i][j] = cut_one;
      csound[i][j] = c0_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

void PairSPHDelta::init_style()
{
  neighbor->add_request(this);
}

/* ---------------------------------------------------------------------- */

double PairSPHDelta::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/delta coeffs are not set");
  cut[j][i] = cut[i][j];
  delta[j][i] = delta[i][j];
  csound[j][i] = csound[i][j];
  pair_tables(i, j);
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

int PairSPHDelta::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    buf[m++] = grad[j][0];
    buf[m++] = grad[j][1];
    buf[m++] = grad[j][2];
  }
  return m;
}

void PairSPHDelta::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    grad[i][0] = buf[m++];
    grad[i][1] = buf[m++];
    grad[i][2] = buf[m++];
  }
}

int PairSPHDelta::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  if (commstage == 1) {
    for (int i = first; i < last; i++) {
      buf[m++] = dpos[i];
      buf[m++] = dneg[i];
    }
    return m;
  }
  for (int i = first; i < last; i++)
    for (int k = 0; k < 9; k++) buf[m++] = renorm[i][k];
  return m;
}

void PairSPHDelta::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  if (commstage == 1) {
    for (int i = 0; i < n; i++) {
      dpos[list[i]] += buf[m++];
      dneg[list[i]] += buf[m++];
    }
    return;
  }
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    for (int k = 0; k < 9; k++) renorm[j][k] += buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

double PairSPHDelta::memory_usage()
{
  return Pair::memory_usage() + 16.0 * nmax * sizeof(double);
}
