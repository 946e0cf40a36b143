/* ----------------------------------------------------------------------
   lmpsed plugin: fix sph/xsph

   XSPH correction of the particle advection velocity (Vetsch 2012, 4.32):

     dr_i/dt = u_i + Delta u_i,
     Delta u_i = epsilon_X sum_j m_j (u_j - u_i) / rho_ij W_ij,
     rho_ij = (rho_i + rho_j)/2, W = Lucy kernel with support h,

   the sum over the neighbours j that are also in the fix group.

   Hook into fix sph: fix sph moves x by dt v^{n+1/2} in initial_integrate
   and uses vest (its velocity estimate at t^n, also on the ghosts) for
   the pair forces. This fix evaluates Delta u in post_force of step n
   from x^n, rho^n and vest^n of owned and ghost atoms (the same state the
   pair styles just used), and in initial_integrate of step n+1 adds
   dt Delta u^n to x (order relative to fix sph does not matter: both
   only add to x). v, vest, rho are not changed: momentum and continuity
   keep the uncorrected velocity, as in the thesis (4.32 enters 4.16
   only). epsilon 0 leaves LAMMPS' trajectory bit-for-bit unchanged.

   Restart: Delta u^n of the owned atoms is written per atom; after
   read_restart the first set-up uses it instead of evaluating it again
   from the set-up's state (where fix sph has reset vest = v), so that
   step n+1 moves the atoms as without the restart.
------------------------------------------------------------------------- */

#include "fix_sph_xsph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include "sph_common.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

using sph_common::lucy_w;

/* ---------------------------------------------------------------------- */

FixSPHXSPH::FixSPHXSPH(LAMMPS *lmp, int narg, char **arg) :
    FixCarriedState(lmp, narg, arg), dv(nullptr), list(nullptr), valid(0), grow_registered(0)
{
  if ((atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Fix sph/xsph requires atom attributes density and velocity estimates, "
               "e.g. in atom_style sph");
  if (narg != 5) error->all(FLERR, "Illegal fix sph/xsph command: fix ID group sph/xsph epsilon h");
  epsilon = utils::numeric(FLERR, arg[3], false, lmp);
  cut = utils::numeric(FLERR, arg[4], false, lmp);
  if (epsilon < 0.0 || cut <= 0.0)
    error->all(FLERR, "Illegal fix sph/xsph command: need epsilon >= 0 and h > 0");
  nmax = 0;
  ready = 0;
  dtv = 0.0;
  vector_flag = 1;
  size_vector = 1;
  global_freq = 1;
  extvector = 0;
  comm_forward = 3;
  restart_global = 1;
  restart_peratom = 1;
  saved.width = 3;
  // GROW only carries values read from a restart file to the first set-up, which drops it (a fix defined
  // after the first run gets no restart data); registered here, where Atom finds this fix's index
  atom->add_callback(Atom::RESTART);
  atom->add_callback(Atom::GROW);
  grow_registered = 1;
}

FixSPHXSPH::~FixSPHXSPH()
{
  if (modify->get_fix_by_id(id)) {
    atom->delete_callback(id, Atom::RESTART);
    if (grow_registered) atom->delete_callback(id, Atom::GROW);
  }
  saved.destroy(memory);
  memory->destroy(dv);
}

int FixSPHXSPH::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixSPHXSPH::init()
{
  valid = 0;    // init() may be followed by atom migration (write_restart without noinit)
  dtv = update->dt;
  if (!force->pair) error->all(FLERR, "Fix sph/xsph requires a pair style");
  if (cut > force->pair->cutforce + neighbor->skin)
    error->all(FLERR, "Fix sph/xsph: h = {} exceeds the neighbour list cut-off {}", cut,
               force->pair->cutforce + neighbor->skin);
  neighbor->add_request(this, NeighConst::REQ_FULL);
}

void FixSPHXSPH::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

void FixSPHXSPH::reset_dt()
{
  dtv = update->dt;
}

void FixSPHXSPH::setup(int vflag)
{
  valid = 1;
  if (grow_registered) {    // the first set-up: values from a restart file are used now or never
    atom->delete_callback(id, Atom::GROW);
    grow_registered = 0;
  }
  if (restore) {
    use_saved();
    return;
  }
  // fix sph sets vest = v of owned atoms only in its setup_pre_force, after the ghosts were
  // sent: send vest once more so that the first correction sees the same velocities everywhere
  if (epsilon != 0.0) comm->forward_comm(this);
  post_force(vflag);
}

int FixSPHXSPH::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  double **vest = atom->vest;
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    buf[m++] = vest[j][0];
    buf[m++] = vest[j][1];
    buf[m++] = vest[j][2];
  }
  return m;
}

void FixSPHXSPH::unpack_forward_comm(int n, int first, double *buf)
{
  double **vest = atom->vest;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    vest[i][0] = buf[m++];
    vest[i][1] = buf[m++];
    vest[i][2] = buf[m++];
  }
}

/* ----------------------------------------------------------------------
   Delta u of every owned atom in the group, from x, rho, vest
------------------------------------------------------------------------- */

void FixSPHXSPH::post_force(int /*vflag*/)
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(dv);
    memory->create(dv, nmax, 3, "sph/xsph:dv");
  }
  const int nlocal = atom->nlocal;
  if (nlocal > 0) memset(&dv[0][0], 0, sizeof(double) * 3 * nlocal);
  ready = 1;
  if (epsilon == 0.0) return;

  double **x = atom->x;
  double **v = atom->vest;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int dim = domain->dimension;
  const double cutsq = cut * cut;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq) continue;
      const double w = mass[type[j]] * lucy_w(rsq, cut, dim) / (0.5 * (rho[i] + rho[j]));
      sx += w * (v[j][0] - v[i][0]);
      sy += w * (v[j][1] - v[i][1]);
      sz += w * (v[j][2] - v[i][2]);
    }
    dv[i][0] = epsilon * sx;
    dv[i][1] = epsilon * sy;
    dv[i][2] = epsilon * sz;
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHXSPH::initial_integrate(int /*vflag*/)
{
  if (!ready || epsilon == 0.0) return;
  double **x = atom->x;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & groupbit) {
      x[i][0] += dtv * dv[i][0];
      x[i][1] += dtv * dv[i][1];
      x[i][2] += dtv * dv[i][2];
    }
  }
}

/* ----------------------------------------------------------------------
   vector 1: largest |Delta u| over the group [m/s]
------------------------------------------------------------------------- */

double FixSPHXSPH::compute_vector(int /*n*/)
{
  double mx = 0.0;
  if (ready) {
    int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) {
        const double d = sqrt(dv[i][0] * dv[i][0] + dv[i][1] * dv[i][1] + dv[i][2] * dv[i][2]);
        if (d > mx) mx = d;
      }
  }
  double all;
  MPI_Allreduce(&mx, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all;
}

double FixSPHXSPH::memory_usage()
{
  return 3.0 * nmax * sizeof(double);
}

/* ----------------------------------------------------------------------
   restart: global {valid}, per atom {4, Delta u}; after read_restart the
   values follow their atoms (Atom::GROW) until the first set-up
------------------------------------------------------------------------- */

void FixSPHXSPH::use_saved()
{
  if (atom->nmax > nmax) {
    nmax = atom->nmax;
    memory->destroy(dv);
    memory->create(dv, nmax, 3, "sph/xsph:dv");
  }
  for (int i = 0; i < atom->nlocal; i++)
    for (int k = 0; k < 3; k++) dv[i][k] = saved.a[i][k];
  ready = 1;
  restore = 0;
  saved.destroy(memory);
}

void FixSPHXSPH::write_restart(FILE *fp)
{
  const double flag = (valid && ready) ? 1.0 : 0.0;
  restart_common::write_global(comm, fp, &flag, 1);
}

void FixSPHXSPH::restart(char *buf)
{
  if (static_cast<int>(((double *) buf)[0]) == 0) return;
  restore = 1;
  saved.grow(memory, atom->nmax);
}

int FixSPHXSPH::pack_restart(int i, double *buf)
{
  const int ok = valid && ready && i < nmax;
  for (int k = 0; k < 3; k++) buf[1 + k] = ok ? dv[i][k] : 0.0;
  buf[0] = 4;
  return 4;
}







