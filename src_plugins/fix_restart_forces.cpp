/* ----------------------------------------------------------------------
   lmpsed plugin: fix restart/forces

   A velocity-Verlet step n+1 starts from the forces and rates that step n
   left in the atom arrays: f (and torque) for the first half-kick of
   fix sph, nve/sphere and rigid, drho and desph for the first half-step
   of fix sph and sph/stationary. None of them is in a restart file, so a
   run resumed with read_restart re-evaluates them at its set-up, where
   fix sph also resets vest = v: the resumed run then differs from the
   uninterrupted one by more than round-off (docs: fix_restart_forces.md).

   This fix writes them to the restart file (per atom: f, [torque],
   [drho], [desph], as the atom style has them) and, when a fix of the
   same ID and style is defined after read_restart, puts them back into
   the atom arrays in its setup(), after every fix defined before it has
   added its set-up forces. The values travel with their atoms (exchange,
   sort, any number of ranks) until then. Nothing is done during a run
   (pre_force, requested for setup_pre_force, is empty).
------------------------------------------------------------------------- */

#include "fix_restart_forces.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixRestartForces::FixRestartForces(LAMMPS *lmp, int narg, char **arg) :
    FixCarriedState(lmp, narg, arg), valid(0), grow_registered(0), restored(0), restored_now(0), warned(0)
{
  if (narg != 3) error->all(FLERR, "Illegal fix restart/forces command: fix ID group restart/forces");
  // the atom style fixes the layout (the arrays themselves may not be allocated yet); drho and desph come with
  // the SPH package's styles (sph, hybrid ... sph), which set rho and esph
  has_torque = atom->torque_flag ? 1 : 0;
  has_drho = (atom->rho_flag && atom->esph_flag) ? 1 : 0;
  has_desph = atom->esph_flag ? 1 : 0;
  width = 3 + 3 * has_torque + has_drho + has_desph;
  saved.width = width;
  restart_global = 1;
  restart_peratom = 1;
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  // GROW only carries values read from a restart file to the first set-up, which drops it (a fix defined
  // after the first run gets no restart data); registered here, where Atom finds this fix's index
  atom->add_callback(Atom::RESTART);
  atom->add_callback(Atom::GROW);
  grow_registered = 1;
}

FixRestartForces::~FixRestartForces()
{
  if (modify->get_fix_by_id(id)) {
    atom->delete_callback(id, Atom::RESTART);
    if (grow_registered) atom->delete_callback(id, Atom::GROW);
  }
  saved.destroy(memory);
}

int FixRestartForces::setmask()
{
  return PRE_FORCE;    // for setup_pre_force (pre_force itself does nothing); setup() is called for every fix
}

/* ----------------------------------------------------------------------
   before the set-up's forces: the granular walls' contact history as the
   restart file gave it (their set-up, like the pair's, applies the Coulomb
   limit to it), packed per atom by the walls themselves
------------------------------------------------------------------------- */

void FixRestartForces::setup_pre_force(int /*vflag*/)
{
  wall_history.clear();
  if (!restore) return;
  std::vector<double> buf(4096);
  for (auto *w : modify->get_fix_by_style("^wall/gran")) {
    WallHistory h{w, {}, {}};
    const int nlocal = atom->nlocal;
    h.offset.assign(nlocal + 1, 0);
    for (int i = 0; i < nlocal; i++) {
      const int n = w->pack_exchange(i, buf.data());
      if (n > (int) buf.size()) error->one(FLERR, "Fix restart/forces: fix {} packs {} values per atom", w->id, n);
      h.values.insert(h.values.end(), buf.begin(), buf.begin() + n);
      h.offset[i + 1] = (int) h.values.size();
    }
    wall_history.push_back(std::move(h));
  }
}

/* ----------------------------------------------------------------------
   init() may be followed by atom migration (write_restart without noinit),
   which moves f etc. of the owned atoms out of step with the atoms
------------------------------------------------------------------------- */

void FixRestartForces::init()
{
  valid = 0;
  check_order(restore);
}

/* ----------------------------------------------------------------------
   the values put back must be the final ones of the set-up: every fix that
   adds to f at set-up (POST_FORCE) must come before this one, every rigid
   integrator (which sums f into its bodies at set-up) after it
------------------------------------------------------------------------- */

void FixRestartForces::check_order(int fatal)
{
  // (fix pair copies a pair style's per-atom values at post_force and leaves f alone)
  static const char *exempt[] = {"sph/xsph", "sph/shift", "enforce2d", "restart/forces", "grain/substep", "pair"};
  const auto &fixes = modify->get_fix_list();
  int me = -1;
  for (int i = 0; i < (int) fixes.size(); i++)
    if (fixes[i] == this) me = i;
  std::string problem;
  for (int i = 0; i < (int) fixes.size() && problem.empty(); i++) {
    Fix *other = fixes[i];
    if (i < me && utils::strmatch(other->style, "^rigid"))
      problem = fmt::format("fix {} ({}) sums the forces at set-up: define fix {} before it", other->id,
                            other->style, id);
    if (i > me && (modify->fmask[i] & POST_FORCE)) {
      int skip = 0;
      for (const char *s : exempt)
        if (strcmp(other->style, s) == 0) skip = 1;
      if (!skip)
        problem = fmt::format("fix {} ({}) adds forces at set-up: define fix {} after it", other->id,
                              other->style, id);
    }
  }
  if (problem.empty()) return;
  if (fatal) error->all(FLERR, "Fix restart/forces: {}", problem);
  if (comm->me == 0 && !warned) error->warning(FLERR, "Fix restart/forces: {} (needed when resuming)", problem);
  warned = 1;
}

/* ---------------------------------------------------------------------- */

void FixRestartForces::setup(int /*vflag*/)
{
  restored_now = restore;    // read by fixes defined after this one in the same set-up (fix grain/substep)
  if (grow_registered) {    // the first set-up: values from a restart file are used now or never
    atom->delete_callback(id, Atom::GROW);
    grow_registered = 0;
  }
  if (restore) {
    double **f = atom->f;
    double **torque = atom->torque;
    double *drho = atom->drho;
    double *desph = atom->desph;
    const int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double *s = saved.a[i];
      int k = 0;
      f[i][0] = s[k++];
      f[i][1] = s[k++];
      f[i][2] = s[k++];
      if (has_torque) {
        torque[i][0] = s[k++];
        torque[i][1] = s[k++];
        torque[i][2] = s[k++];
      }
      if (has_drho) drho[i] = s[k++];
      if (has_desph) desph[i] = s[k++];
    }
    restore_contact_history();
    for (auto &h : wall_history)
      for (int i = 0; i < nlocal; i++) h.wall->unpack_exchange(i, h.values.data() + h.offset[i]);
    wall_history.clear();
    restored = 1;
    release();
  }
  valid = 1;
}

/* ----------------------------------------------------------------------
   the set-up's contact evaluation (pair granular, with its history update
   off) still applies the Coulomb limit to the stored history of every
   sliding contact, with the set-up's full-step velocities in the damping
   term instead of the half-step ones of the last step: the history the
   uninterrupted run carries on with is the restart file's. It is still in
   the per-atom arrays of fix NEIGH_HISTORY (nothing has moved them into
   the pair lists' copy since this set-up's post_neighbor): rebuild the
   lists (same positions: the same lists, with their touch flags) and let
   the fix fill the lists' copy from them again
------------------------------------------------------------------------- */

void FixRestartForces::restore_contact_history()
{
  auto history = modify->get_fix_by_style("^NEIGH_HISTORY");
  if (history.empty()) return;
  neighbor->build(1);
  for (auto *h : history) h->setup_post_neighbor();
}

void FixRestartForces::release()
{
  restore = 0;
  saved.destroy(memory);
}

double FixRestartForces::compute_scalar()
{
  return restored;
}

/* ----------------------------------------------------------------------
   "restored_now": 1 while the set-up in which this fix put the saved values
   back is under way (until its next set-up), for the fixes after it
------------------------------------------------------------------------- */

void *FixRestartForces::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "restored_now") == 0) return &restored_now;
  return nullptr;
}

/* ----------------------------------------------------------------------
   restart file: global {valid, width}, per atom {width + 1, values}
------------------------------------------------------------------------- */

void FixRestartForces::write_restart(FILE *fp)
{
  const double list[2] = {(double) valid, (double) width};
  restart_common::write_global(comm, fp, list, 2);
}

void FixRestartForces::restart(char *buf)
{
  const auto *list = (const double *) buf;
  const int flag = static_cast<int>(list[0]);
  const int w = static_cast<int>(list[1]);
  if (flag && w == width) {
    restore = 1;
    saved.grow(memory, atom->nmax);
  } else if (comm->me == 0) {
    if (!flag)
      error->warning(FLERR, "Fix restart/forces {}: the restart file holds no valid forces (written before the "
                     "first run or after an init, e.g. write_restart without noinit): they are re-evaluated", id);
    else
      error->warning(FLERR, "Fix restart/forces {}: the restart file holds {} values per atom, this atom style {}: "
                     "forces are re-evaluated", id, w, width);
  }
}

int FixRestartForces::pack_restart(int i, double *buf)
{
  int m = 1;
  if (valid) {
    buf[m++] = atom->f[i][0];
    buf[m++] = atom->f[i][1];
    buf[m++] = atom->f[i][2];
    if (has_torque) {
      buf[m++] = atom->torque[i][0];
      buf[m++] = atom->torque[i][1];
      buf[m++] = atom->torque[i][2];
    }
    if (has_drho) buf[m++] = atom->drho[i];
    if (has_desph) buf[m++] = atom->desph[i];
  } else {
    while (m <= width) buf[m++] = 0.0;
  }
  buf[0] = m;
  return m;
}




/* ---------------------------------------------------------------------- */





double FixRestartForces::memory_usage()
{
  return (double) saved.nmax * width * sizeof(double);
}
