/* ----------------------------------------------------------------------
   lmpsed plugin: pair style sph/taitwater/delta

   The pressure force, artificial viscosity, continuity equation and
   thermal-energy rate of pair sph/taitwater (Tait equation of state,
   gamma = 7; Monaghan's viscosity on approaching pairs; Lucy kernel)
   together with the density-diffusion term of pair sph/delta in its
   variants molteni, fourtakas (also with its limiter "dissipative global")
   and antuono (its gradient pass first), computed in one traversal of the
   neighbour list; keyword split
   takes the column pressure of pair sph/split out of the pairs. Results equal those of
   "hybrid/overlay sph/taitwater sph/delta ..." up to the summation order.
   With the trailing keyword "morris" the viscous term is Morris' (1997)
   physical viscosity of pair sph/taitwater/morris instead, and the
   coefficient alpha is the dynamic viscosity mu [Pa s]. With "eddy" the
   eddy viscosity nu_t of pair sph/mixing_length (listed before this style
   with "forces no") is added in the same loop, in its Morris form
   m_i m_j (rho_i nu_i + rho_j nu_j) / (rho_i rho_j) on the pairs it is set
   for, instead of in a pass of its own.
------------------------------------------------------------------------- */

#include "pair_sph_taitwater_delta.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairSPHTaitwaterDelta::PairSPHTaitwaterDelta(LAMMPS *lmp) : PairSPHDelta(lmp)
{
  if (atom->esph_flag != 1)
    error->all(FLERR, "Pair sph/taitwater/delta requires atom attribute energy, e.g. in atom_style sph");
  rho0t = c0t = bt = prho = nullptr;
  visc = mvisc = meps = nullptr;
  nmaxp = 0;
  morris = eddy = split = 0;
  eddy_seen = 0.0;
  nut = nullptr;
  ecut = nullptr;
}

PairSPHTaitwaterDelta::~PairSPHTaitwaterDelta()
{
  memory->destroy(rho0t);
  memory->destroy(c0t);
  memory->destroy(bt);
  memory->destroy(visc);
  memory->destroy(mvisc);
  memory->destroy(meps);
  memory->destroy(prho);
}

/* ----------------------------------------------------------------------
   pair_style sph/taitwater/delta molteni | fourtakas gx gy gz rho0 [gamma]
------------------------------------------------------------------------- */

void PairSPHTaitwaterDelta::settings(int narg, char **arg)
{
  if (narg == 0)
    error->all(FLERR, "Illegal pair_style sph/taitwater/delta command: name the variant (molteni | fourtakas ...)");
  morris = eddy = split = 0;
  for (int k = 1; k < narg; k++)
    if (strcmp(arg[k], "split") == 0) {    // split zs rho0 c0 gx gy gz [background pb]: as pair sph/split
      const std::string problem = column.read(lmp, narg - k - 1, arg + k + 1);
      if (!problem.empty())
        error->all(FLERR, "Illegal pair_style sph/taitwater/delta command: split {} (split zs rho0 c0 gx gy gz "
                   "[background pb])", problem);
      split = 1;
      narg = k;
      break;
    }
  while (narg > 1 && (strcmp(arg[narg - 1], "morris") == 0 || strcmp(arg[narg - 1], "eddy") == 0)) {
    if (strcmp(arg[narg - 1], "morris") == 0) morris = 1;
    else eddy = 1;
    narg--;
  }
  PairSPHDelta::settings(narg, arg);
  if (dissipative != 0 && dissipative != GLOBAL)
    error->all(FLERR, "Pair sph/taitwater/delta has the variants molteni, fourtakas (also 'dissipative global') "
               "and antuono; use hybrid/overlay sph/taitwater sph/delta for 'dissipative pair'");
  gradient_delta_pairs = 1;    // antuono: the density gradient over the diffusion's pairs, as sph/delta's list
  record_pairs = 1;            // antuono: its gradient pass files the pairs within the support for loop()
}

/* ---------------------------------------------------------------------- */

void PairSPHTaitwaterDelta::allocate_tait()
{
  allocate();
  const int n = atom->ntypes;
  memory->create(rho0t, n + 1, "pair:rho0t");
  memory->create(c0t, n + 1, "pair:c0t");
  memory->create(bt, n + 1, "pair:bt");
  memory->create(visc, n + 1, n + 1, "pair:visc");
  memory->create(mvisc, n + 1, n + 1, "pair:mvisc");
  memory->create(meps, n + 1, n + 1, "pair:meps");
  for (int i = 0; i <= n; i++) {
    rho0t[i] = c0t[i] = bt[i] = 0.0;
    for (int j = 0; j <= n; j++) visc[i][j] = mvisc[i][j] = meps[i][j] = 0.0;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J rho0 c0 alpha h delta
------------------------------------------------------------------------- */

void PairSPHTaitwaterDelta::coeff(int narg, char **arg)
{
  if (narg != 7)
    error->all(FLERR, "Incorrect args for pair_style sph/taitwater/delta coefficients: I J rho0 c0 alpha h delta");
  if (!allocated) allocate_tait();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double alpha_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double cut_one = utils::numeric(FLERR, arg[5], false, lmp);
  const double delta_one = utils::numeric(FLERR, arg[6], false, lmp);
  if (rho0_one <= 0.0 || c0_one <= 0.0 || alpha_one < 0.0 || cut_one <= 0.0 || delta_one < 0.0)
    error->all(FLERR, "Incorrect args for pair_style sph/taitwater/delta coefficients: need rho0 > 0, c0 > 0, "
               "alpha (morris: mu) >= 0, h > 0, delta >= 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    rho0t[i] = rho0_one;
    c0t[i] = c0_one;
    bt[i] = c0_one * c0_one * rho0_one / 7.0;
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      visc[i][j] = alpha_one;
      cut[i][j] = cut_one;
      delta[i][j] = delta_one;
      csound[i][j] = c0_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

/* ---------------------------------------------------------------------- */

double PairSPHTaitwaterDelta::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "All pair sph/taitwater/delta coeffs are not set");
  cut[j][i] = cut[i][j];
  delta[j][i] = delta[i][j];
  csound[j][i] = csound[i][j];
  visc[j][i] = visc[i][j];
  // Monaghan's viscosity with one division per pair: alpha (c_i + c_j) h and 0.01 h^2
  mvisc[i][j] = mvisc[j][i] = visc[i][j] * (c0t[i] + c0t[j]) * cut[i][j];
  meps[i][j] = meps[j][i] = 0.01 * cut[i][j] * cut[i][j];
  pair_tables(i, j);
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

void PairSPHTaitwaterDelta::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (variant == ANTUONO) {
    gradient_pass();    // the renormalised density gradient of owned atoms and ghosts (grow_work, volumes)
  } else {
    grow_work();
    volumes();
  }

  // p / rho^2 of every owned and ghost atom once per step (Tait, gamma = 7)
  double *rho = atom->rho;
  int *type = atom->type;
  const int nall = atom->nlocal + atom->nghost;
  if (atom->nmax > nmaxp) {
    nmaxp = atom->nmax;
    memory->destroy(prho);
    memory->create(prho, nmaxp, "pair:sph/taitwater/delta:prho");
  }
  for (int k = 0; k < nall; k++) {
    const int t = type[k];
    if (rho0t[t] > 0.0 && rho[k] > 0.0) {
      const double s = rho[k] / rho0t[t];
      const double s3 = s * s * s;
      // split: the pairs act with p - p_R (p_R the column's pressure, as pair sph/split removes it)
      const double p = bt[t] * (s3 * s3 * s - 1.0) - (split ? column.removed(atom->x[k]) : 0.0);
      prho[k] = p / (rho[k] * rho[k]);
    } else {
      prho[k] = 0.0;
    }
  }
  if (dissipative == GLOBAL) limit_weights();   // the limiter's per-atom weights, as PairSPHDelta::global_loop

  if (eddy) eddy_setup();
  if (variant == MOLTENI) dispatch<MOLTENI>();
  else if (variant == FOURTAKAS) dispatch<FOURTAKAS>();
  else dispatch<ANTUONO>();

  if (vflag_fdotr) virial_fdotr_compute();
}

template <int VARIANT> void PairSPHTaitwaterDelta::dispatch()
{
  if (VARIANT == FOURTAKAS && dissipative == GLOBAL) {
    if (morris) {
      if (eddy) loop<VARIANT, 1, 1, 1>();
      else loop<VARIANT, 1, 0, 1>();
    } else {
      if (eddy) loop<VARIANT, 0, 1, 1>();
      else loop<VARIANT, 0, 0, 1>();
    }
    return;
  }
  if (morris) {
    if (eddy) loop<VARIANT, 1, 1, 0>();
    else loop<VARIANT, 1, 0, 0>();
  } else {
    if (eddy) loop<VARIANT, 0, 1, 0>();
    else loop<VARIANT, 0, 0, 0>();
  }
}

/* ----------------------------------------------------------------------
   eddy: nu_t and the pairs of pair sph/mixing_length, which must have
   computed (its gradient pass, forces no) before this style in this step
------------------------------------------------------------------------- */

void PairSPHTaitwaterDelta::eddy_setup()
{
  Pair *ml = force->pair_match("sph/mixing_length", 1, 0);
  if (!ml)
    error->all(FLERR, "Pair sph/taitwater/delta eddy needs one pair sph/mixing_length (forces no) in the same "
               "hybrid/overlay");
  int dim = 0;
  const auto *count = (const double *) ml->extract("compute_count", dim);
  const auto *forces = (const int *) ml->extract("forces", dim);
  if (!count || !forces) error->all(FLERR, "Pair sph/taitwater/delta eddy: pair sph/mixing_length gives no state");
  if (*forces)
    error->all(FLERR, "Pair sph/taitwater/delta eddy: give pair sph/mixing_length 'forces no' (the eddy "
               "viscosity would be applied twice)");
  if (!(*count > eddy_seen))
    error->all(FLERR, "Pair sph/taitwater/delta eddy: pair sph/mixing_length must come before "
               "sph/taitwater/delta in pair_style hybrid/overlay (its nu_t of this step is needed first)");
  eddy_seen = *count;
  int ncol = 0;
  nut = (double *) ml->extract_peratom("nu_t", ncol);
  ecut = (double **) ml->extract("cut", dim);
  if (!nut || !ecut) error->all(FLERR, "Pair sph/taitwater/delta eddy: pair sph/mixing_length gives no nu_t");
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++)
      if (ecut[i][j] > 0.0 && (setflag[MIN(i, j)][MAX(i, j)] == 0 || ecut[i][j] != cut[i][j]))
        error->all(FLERR, "Pair sph/taitwater/delta eddy: pair sph/mixing_length's support of types {} {} ({}) "
                   "is not this style's", i, j, ecut[i][j]);
}

/* ---------------------------------------------------------------------- */

template <int VARIANT, int MORRIS, int EDDY, int LIMIT> void PairSPHTaitwaterDelta::loop()
{
  double **x = atom->x;
  double **f = atom->f;
  double **v = atom->vest;
  double *rho = atom->rho;
  double *drho = atom->drho;
  double *desph = atom->desph;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double ppos = 0.0, pneg = 0.0;
  // fix sph/shift's first-pass sums in this loop (sums pair): i in its group, j in its support, both ways
  int *mask = atom->mask;
  sph_common::ShiftSums *ss = (shift.active && shift.nmax >= nlocal + atom->nghost) ? &shift : nullptr;
  const int sgbit = ss ? ss->groupbit : 0, ssbit = ss ? ss->supportbit : 0;
  double *slam = ss ? ss->lambda : nullptr;
  double **sgrad = ss ? ss->gradc : nullptr;
  // antuono: the pairs within the support that its gradient pass filed in this compute(), in the list's order
  int *nearj = (VARIANT == ANTUONO && record_pairs) ? near_j.data() : nullptr;
  const double *nearr = nearj ? near_r.data() : nullptr;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    int *jlist = nearj ? nearj + near_first[ii] : firstneigh[i];
    const int jnum = nearj ? near_first[ii + 1] - near_first[ii] : numneigh[i];
    const double *rlist = nearj ? nearr + near_first[ii] : nullptr;
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double vxi = v[i][0], vyi = v[i][1], vzi = v[i][2];
    const double rhoi = rho[i], pi = prho[i], mi = mass[itype], voli = vol[i];
    const double *cutsqi = cutsq[itype];
    const double *cuti = cut[itype];
    const double *kfaci = kfac[itype];
    const double *coefi = dcoef[itype];
    const double *agami = agam[itype];
    const double *deltai = delta[itype];
    const double *visci = visc[itype];
    const double *mvisci = mvisc[itype];
    const double *mepsi = meps[itype];
    const double *ecuti = EDDY ? ecut[itype] : nullptr;
    const double *gi = (VARIANT == ANTUONO) ? grad[i] : nullptr;
    const double nui = EDDY ? nut[i] : 0.0;
    const double ewi = LIMIT ? ewt[i] : 0.0;
    const double *csi = csound[itype];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, desphi = 0.0, posi = 0.0, negi = 0.0;
    const int sgi = ss && (mask[i] & sgbit);                        // i is shifted: its sums from j
    const int ssi = ss && (mask[i] & ssbit) && rhoi > 0.0;          // i fills j's kernel
    const double svi = ssi ? voli : 0.0;                            // m_i / rho_i (volumes())
    double sacc[4] = {0.0, 0.0, 0.0, 0.0};    // i's kernel sum and gradient from its j

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double delx = xi - x[j][0];
      const double dely = yi - x[j][1];
      const double delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (!rlist && rsq >= cutsqi[jtype]) continue;    // (the filed pairs are within it)

      const double h = cuti[jtype];
      const double r = rlist ? rlist[jj] : sqrt(rsq);
      const double u = h - r;
      const double wfd = kfaci[jtype] * u * u;    // dW/dr / r of the Lucy kernel (lucy_wfd)
      const double mj = mass[jtype];
      const double rhoj = rho[j];

      if (ss) {    // as fix sph/shift's first pass (its support H = this pair's h, checked by the fix)
        const int toi = sgi && (mask[j] & ssbit) && rhoj > 0.0;
        const int toj = ssi && (mask[j] & sgbit) && (newton_pair || j < nlocal);
        if (toi || toj)
          sph_common::shift_pair(*ss, toi, toj, r, wfd, svi, toi ? vol[j] : 0.0, delx, dely, delz, sacc, slam[j],
                                 sgrad[j]);
      }

      const double velx = vxi - v[j][0];
      const double vely = vyi - v[j][1];
      const double velz = vzi - v[j][2];
      const double dvdr = delx * velx + dely * vely + delz * velz;
      double fpair, de, fvx = 0.0, fvy = 0.0, fvz = 0.0;   // (de: += the eddy heating below)
      if (MORRIS) {
        // pressure and Morris' viscosity, as sph/taitwater/morris: a force along the velocity difference
        const double fvisc = 2.0 * visci[jtype] / (rhoi * rhoj) * mi * mj * wfd;
        fpair = -mi * mj * (pi + prho[j]) * wfd;
        de = -0.5 * (fpair * dvdr + fvisc * (velx * velx + vely * vely + velz * velz));
        fvx = velx * fvisc;
        fvy = vely * fvisc;
        fvz = velz * fvisc;
      } else {
        // pressure and Monaghan's viscosity (approaching pairs), as sph/taitwater
        // (sph/taitwater's -alpha (c_i + c_j) mu / (rho_i + rho_j), mu = h dvdr / (r^2 + 0.01 h^2), with one division)
        double fvisc = 0.0;
        if (dvdr < 0.0) fvisc = -(mvisci[jtype] * dvdr) / ((rsq + mepsi[jtype]) * (rhoi + rhoj));
        fpair = -mi * mj * (pi + prho[j] + fvisc) * wfd;
        de = -0.5 * fpair * dvdr;
      }
      if (EDDY && ecuti[jtype] > 0.0 && rsq > 0.0 && (nui != 0.0 || nut[j] != 0.0)) {
        // the mixing-length eddy viscosity, as sph/mixing_length: m_i nu_i V_j + m_j nu_j V_i = m_i m_j
        // (mu_i + mu_j) / (rho_i rho_j) with mu = rho nu_t
        const double fe = (mi * nui * vol[j] + mj * nut[j] * voli) * wfd;
        fvx += velx * fe;
        fvy += vely * fe;
        fvz += velz * fe;
        de += -0.5 * fe * (velx * velx + vely * vely + velz * velz);
      }
      fxi += delx * fpair + fvx;
      fyi += dely * fpair + fvy;
      fzi += delz * fpair + fvz;
      drhoi += mj * dvdr * wfd;
      desphi += de;

      // density diffusion, as sph/delta
      double di = 0.0, dj = 0.0;
      if (deltai[jtype] != 0.0 && rsq > 0.0) {
        double si, sj;
        if (VARIANT == ANTUONO) {    // as sph/delta: the renormalised gradients of both atoms
          antuono_flux(wfd, rhoj - rhoi, delx, dely, delz, gi, grad[j], si, sj);
        } else {
          single_pass_flux<VARIANT>(wfd, rhoj - rhoi, delx, dely, delz, agami[jtype], si, sj);
        }
        const double coef = coefi[jtype];
        di = coef * vol[j] * si;
        dj = coef * voli * sj;
        if (LIMIT) {    // the energy-raising pairs kept apart, scaled after the loop (limit_finish)
          limit_pair(csi[jtype], ewi, j, di, dj, newton_pair || j < nlocal, ppos, pneg, posi, negi);
          di = dj = 0.0;
        }
      }
      drhoi += di;

      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair + fvx;
        f[j][1] -= dely * fpair + fvy;
        f[j][2] -= delz * fpair + fvz;
        desph[j] += de;
        drho[j] += mi * dvdr * wfd + dj;
      }
      if (evflag) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fpair, delx, dely, delz);
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    drho[i] += drhoi;
    desph[i] += desphi;
    if (LIMIT) {
      dpos[i] += posi;
      dneg[i] += negi;
    }
    if (ss) {
      slam[i] += sacc[0];
      sgrad[i][0] += sacc[1];
      sgrad[i][1] += sacc[2];
      sgrad[i][2] += sacc[3];
    }
  }
  if (LIMIT) limit_finish(ppos, pneg);
  if (ss) ss->count += 1.0;
}

/* ----------------------------------------------------------------------
   shift_sums: the address of this style's ShiftSums, which fix sph/shift
   ... sums pair fills and activates in its pre_force
------------------------------------------------------------------------- */

void *PairSPHTaitwaterDelta::extract(const char *str, int &dim)
{
  if (strcmp(str, "shift_sums") == 0) {
    dim = 0;
    return (void *) &shift;
  }
  return PairSPHDelta::extract(str, dim);
}

/* ---------------------------------------------------------------------- */

double PairSPHTaitwaterDelta::memory_usage()
{
  return PairSPHDelta::memory_usage() + (double) nmaxp * sizeof(double) +
         (double) (near_j.capacity() + near_first.capacity()) * sizeof(int) +
         (double) near_r.capacity() * sizeof(double);
}
