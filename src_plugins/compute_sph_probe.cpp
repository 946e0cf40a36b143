/* ----------------------------------------------------------------------
   lmpsed plugin: compute sph/probe

   Shepard interpolation of the SPH particles of the group onto fixed
   probe points (a line, a grid or a list read from a file):

     S_p = sum_j V_j W(|x_p - x_j|),  V_j = m_j / rho_j  (per-type mass)
     f_p = sum_j f_j V_j W(|x_p - x_j|) / S_p,  f = vx, vy, vz, rho, p

   with W the Lucy kernel of support H of LAMMPS' SPH package and p the
   Tait pressure of sph/taitwater, B ((rho/rho0)^7 - 1), B = c0^2 rho0/7.
   Each rank loops over its owned atoms of the group; for each atom the
   periodic images that can lie within H of the points' bounding box are
   visited and the points within H of each image are found by index
   arithmetic (line, grid) or through bins of the points (file). The
   per-point sums are added over the ranks with MPI_Allreduce. Global
   array: one row per point, columns x y z vx vy vz rho p S_p count.
------------------------------------------------------------------------- */

#include "compute_sph_probe.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "sph_common.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

using namespace LAMMPS_NS;

using sph_common::lucy_w;

ComputeSPHProbe::ComputeSPHProbe(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), sums(nullptr), sumall(nullptr)
{
  const char *usage =
      "compute ID group sph/probe H rho0 c0 points line x0 y0 z0 x1 y1 z1 N | "
      "points grid x0 y0 z0 x1 y1 z1 nx ny nz | points file FILE";
  if (atom->rho_flag != 1)
    error->all(FLERR, "Compute sph/probe requires atom attribute density, e.g. atom_style sph");
  // optional trailing "correct shepard|linear" (default shepard)
  linear = 0;
  if (narg >= 11 && strcmp(arg[narg - 2], "correct") == 0) {
    if (strcmp(arg[narg - 1], "linear") == 0)
      linear = 1;
    else if (strcmp(arg[narg - 1], "shepard") != 0)
      error->all(FLERR, "Illegal compute sph/probe command: correct shepard|linear");
    narg -= 2;
  }
  nsum = linear ? NSUM_LINEAR : NSUM;
  if (narg < 9 || strcmp(arg[6], "points") != 0) error->all(FLERR, "Illegal compute sph/probe command: {}", usage);
  cut = utils::numeric(FLERR, arg[3], false, lmp);
  rho0 = utils::numeric(FLERR, arg[4], false, lmp);
  c0 = utils::numeric(FLERR, arg[5], false, lmp);
  if (cut <= 0.0 || rho0 <= 0.0 || c0 < 0.0)
    error->all(FLERR, "Illegal compute sph/probe command: need H > 0, rho0 > 0, c0 >= 0");
  B = c0 * c0 * rho0 / 7.0;
  const int dim = domain->dimension;
  cutsq = cut * cut;
  inv_cut = 1.0 / cut;
  wnorm = lucy_w(0.0, cut, dim);

  if (strcmp(arg[7], "line") == 0) {
    if (narg != 15) error->all(FLERR, "Illegal compute sph/probe command: {}", usage);
    mode = LINE;
    double a[3], b[3];
    for (int d = 0; d < 3; d++) {
      a[d] = utils::numeric(FLERR, arg[8 + d], false, lmp);
      b[d] = utils::numeric(FLERR, arg[11 + d], false, lmp);
    }
    npoints = utils::inumeric(FLERR, arg[14], false, lmp);
    if (npoints < 1) error->all(FLERR, "Compute sph/probe: line needs N >= 1 points");
    if (dim == 2) a[2] = b[2] = 0.0;
    double len = 0.0;
    for (int d = 0; d < 3; d++) len += (b[d] - a[d]) * (b[d] - a[d]);
    len = std::sqrt(len);
    for (int d = 0; d < 3; d++) {
      lx0[d] = a[d];
      le[d] = (len > 0.0) ? (b[d] - a[d]) / len : 0.0;
    }
    dl = (npoints > 1) ? len / (npoints - 1) : 0.0;
    pts.resize(3 * npoints);
    for (int k = 0; k < npoints; k++) {
      const double t = (npoints > 1) ? (double) k / (npoints - 1) : 0.0;
      for (int d = 0; d < 3; d++) pts[3 * k + d] = a[d] + t * (b[d] - a[d]);
    }
  } else if (strcmp(arg[7], "grid") == 0) {
    if (narg != 17) error->all(FLERR, "Illegal compute sph/probe command: {}", usage);
    mode = GRID;
    double a[3], b[3];
    for (int d = 0; d < 3; d++) {
      a[d] = utils::numeric(FLERR, arg[8 + d], false, lmp);
      b[d] = utils::numeric(FLERR, arg[11 + d], false, lmp);
      gn[d] = utils::inumeric(FLERR, arg[14 + d], false, lmp);
      if (gn[d] < 1) error->all(FLERR, "Compute sph/probe: grid needs nx, ny, nz >= 1");
    }
    if (dim == 2) {
      if (gn[2] != 1) error->all(FLERR, "Compute sph/probe: grid needs nz = 1 in 2D");
      a[2] = b[2] = 0.0;
    }
    const bigint n = (bigint) gn[0] * gn[1] * gn[2];
    if (n > MAXSMALLINT) error->all(FLERR, "Compute sph/probe: too many grid points");
    npoints = (int) n;
    for (int d = 0; d < 3; d++) {
      gx0[d] = a[d];
      gd[d] = (gn[d] > 1) ? (b[d] - a[d]) / (gn[d] - 1) : 0.0;
    }
    pts.resize(3 * (size_t) npoints);
    int p = 0;
    for (int k = 0; k < gn[2]; k++)
      for (int j = 0; j < gn[1]; j++)
        for (int i = 0; i < gn[0]; i++, p++) {
          const int idx[3] = {i, j, k};
          for (int d = 0; d < 3; d++) {
            const double t = (gn[d] > 1) ? (double) idx[d] / (gn[d] - 1) : 0.0;
            pts[3 * p + d] = a[d] + t * (b[d] - a[d]);
          }
        }
  } else if (strcmp(arg[7], "file") == 0) {
    if (narg != 9) error->all(FLERR, "Illegal compute sph/probe command: {}", usage);
    mode = FILEPTS;
    int nread = 0, ok = 1;
    std::string msg;
    if (comm->me == 0) {
      FILE *fp = fopen(arg[8], "r");
      if (!fp) {
        ok = 0;
        msg = fmt::format("Compute sph/probe: cannot open points file {}", arg[8]);
      } else {
        char line[1024];
        int lineno = 0;
        while (fgets(line, sizeof(line), fp)) {
          lineno++;
          char *hash = strchr(line, '#');
          if (hash) *hash = '\0';
          double x, y, z;
          char extra;
          const int got = sscanf(line, "%lg %lg %lg %c", &x, &y, &z, &extra);
          if (got == EOF) continue;    // blank or comment line
          if (got != 3) {
            ok = 0;
            msg = fmt::format("Compute sph/probe: line {} of {} is not 'x y z'", lineno, arg[8]);
            break;
          }
          pts.push_back(x);
          pts.push_back(y);
          pts.push_back(z);
        }
        fclose(fp);
        nread = (int) (pts.size() / 3);
        if (ok && nread == 0) {
          ok = 0;
          msg = fmt::format("Compute sph/probe: no points in {}", arg[8]);
        }
      }
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, world);
    if (!ok) {
      int len = (int) msg.size();
      MPI_Bcast(&len, 1, MPI_INT, 0, world);
      msg.resize(len);
      MPI_Bcast(&msg[0], len, MPI_CHAR, 0, world);
      error->all(FLERR, msg);
    }
    MPI_Bcast(&nread, 1, MPI_INT, 0, world);
    npoints = nread;
    pts.resize(3 * (size_t) npoints);
    MPI_Bcast(pts.data(), 3 * npoints, MPI_DOUBLE, 0, world);
    if (dim == 2)
      for (int p = 0; p < npoints; p++) pts[3 * p + 2] = 0.0;
  } else
    error->all(FLERR, "Illegal compute sph/probe command: {}", usage);

  for (int d = 0; d < 3; d++) {
    bmin[d] = bmax[d] = pts[d];
    for (int p = 1; p < npoints; p++) {
      bmin[d] = std::fmin(bmin[d], pts[3 * p + d]);
      bmax[d] = std::fmax(bmax[d], pts[3 * p + d]);
    }
  }
  if (mode == FILEPTS) setup_bins();

  array_flag = 1;
  size_array_rows = npoints;
  size_array_cols = NCOL;
  size_array_rows_variable = 0;
  extarray = 0;

  memory->create(array, npoints, NCOL, "sph/probe:array");
  memory->create(sums, (bigint) nsum * npoints, "sph/probe:sums");
  memory->create(sumall, (bigint) nsum * npoints, "sph/probe:sumall");
  for (int p = 0; p < npoints; p++) {
    for (int c = 0; c < NCOL; c++) array[p][c] = 0.0;
    for (int d = 0; d < 3; d++) array[p][d] = pts[3 * p + d];
  }
}

ComputeSPHProbe::~ComputeSPHProbe()
{
  memory->destroy(array);
  memory->destroy(sums);
  memory->destroy(sumall);
}

void ComputeSPHProbe::init()
{
  if (domain->triclinic) error->all(FLERR, "Compute sph/probe does not support triclinic boxes");
  if (!atom->mass) error->all(FLERR, "Compute sph/probe requires per-type masses (as the SPH pair styles)");
}

/* bins of the file points: at least H wide, at most max(1000, 8 npoints) bins */

void ComputeSPHProbe::setup_bins()
{
  const int dim = domain->dimension;
  double scale = 1.0;
  const double maxbins = std::fmax(1000.0, 8.0 * npoints);
  while (true) {
    double total = 1.0;
    for (int d = 0; d < 3; d++) {
      const double ext = bmax[d] - bmin[d];
      const double size = cut * scale;
      nbin[d] = (d < dim && ext > size) ? (int) std::floor(ext / size) : 1;
      binsize[d] = (nbin[d] > 1) ? ext / nbin[d] : ((ext > 0.0) ? ext : 1.0);
      total *= nbin[d];
    }
    if (total <= maxbins) break;
    scale *= 2.0;
  }
  const int ntot = nbin[0] * nbin[1] * nbin[2];
  binhead.assign(ntot, -1);
  binnext.assign(npoints, -1);
  for (int p = npoints - 1; p >= 0; p--) {
    int ib[3];
    for (int d = 0; d < 3; d++) {
      ib[d] = (int) std::floor((pts[3 * p + d] - bmin[d]) / binsize[d]);
      ib[d] = (ib[d] < 0) ? 0 : ((ib[d] >= nbin[d]) ? nbin[d] - 1 : ib[d]);
    }
    const int b = (ib[2] * nbin[1] + ib[1]) * nbin[0] + ib[0];
    binnext[p] = binhead[b];
    binhead[b] = p;
  }
}

/* ---------------------------------------------------------------------- */

inline void ComputeSPHProbe::add_point(int p, const double *xa, double vol, const double *f)
{
  const double dx = pts[3 * p] - xa[0];
  const double dy = pts[3 * p + 1] - xa[1];
  const double dz = pts[3 * p + 2] - xa[2];
  const double rsq = dx * dx + dy * dy + dz * dz;
  if (rsq >= cutsq) return;
  // Lucy kernel, as sph_common::lucy_w with the constants hoisted: wnorm (1 + 3q)(1 - q)^3, q = r/H
  const double q = std::sqrt(rsq) * inv_cut;
  const double u = 1.0 - q;
  const double vw = vol * wnorm * (1.0 + 3.0 * q) * u * u * u;
  double *s = sums + (size_t) nsum * p;
  s[0] += vw;
  for (int c = 0; c < 5; c++) s[1 + c] += vw * f[c];
  s[6] += 1.0;
  if (!linear) return;
  // first moments of the weights about the point, in units of H (particle minus point), for the linear fit
  const double r[3] = {-dx * inv_cut, -dy * inv_cut, -dz * inv_cut};
  for (int a = 0; a < 3; a++) s[7 + a] += vw * r[a];
  s[10] += vw * r[0] * r[0];
  s[11] += vw * r[0] * r[1];
  s[12] += vw * r[0] * r[2];
  s[13] += vw * r[1] * r[1];
  s[14] += vw * r[1] * r[2];
  s[15] += vw * r[2] * r[2];
  for (int c = 0; c < 5; c++)
    for (int a = 0; a < 3; a++) s[16 + 3 * c + a] += vw * f[c] * r[a];
}

/* ----------------------------------------------------------------------
   the linear (first-order) fit f(x) = a + b . (x - x_p) / H with weights V_j W: the moment matrix
   M = [S, m^T; m, Q] (m = sum w r, Q = sum w r r^T) and the right-hand side [sum w f, sum w f r];
   a is the value at the point. Returns 0 (keep Shepard's) where M is singular to the tolerance (det of M / S
   below 1e-8: particles on a line or a plane through the point, too few).
------------------------------------------------------------------------- */

static int solve_linear(const double *s, int dim, double *out)
{
  const int n = dim + 1;
  const int axis[3] = {0, 1, 2};
  double M[4][4], R[4][5];
  const double S = s[0];
  const double Q[3][3] = {{s[10], s[11], s[12]}, {s[11], s[13], s[14]}, {s[12], s[14], s[15]}};
  M[0][0] = 1.0;
  for (int a = 0; a < dim; a++) {
    M[0][1 + a] = M[1 + a][0] = s[7 + axis[a]] / S;
    for (int b = 0; b < dim; b++) M[1 + a][1 + b] = Q[axis[a]][axis[b]] / S;
  }
  for (int c = 0; c < 5; c++) {
    R[0][c] = s[1 + c] / S;
    for (int a = 0; a < dim; a++) R[1 + a][c] = s[16 + 3 * c + axis[a]] / S;
  }
  double det = 1.0;
  for (int k = 0; k < n; k++) {    // Gaussian elimination with partial pivoting
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (std::fabs(M[i][k]) > std::fabs(M[piv][k])) piv = i;
    if (std::fabs(M[piv][k]) < 1e-300) return 0;
    if (piv != k) {
      for (int j = 0; j < n; j++) std::swap(M[k][j], M[piv][j]);
      for (int c = 0; c < 5; c++) std::swap(R[k][c], R[piv][c]);
      det = -det;
    }
    det *= M[k][k];
    for (int i = k + 1; i < n; i++) {
      const double fct = M[i][k] / M[k][k];
      for (int j = k; j < n; j++) M[i][j] -= fct * M[k][j];
      for (int c = 0; c < 5; c++) R[i][c] -= fct * R[k][c];
    }
  }
  if (std::fabs(det) < 1e-8) return 0;
  for (int c = 0; c < 5; c++) {    // back substitution; only the constant term is needed
    double x[4];
    for (int i = n - 1; i >= 0; i--) {
      double acc = R[i][c];
      for (int j = i + 1; j < n; j++) acc -= M[i][j] * x[j];
      x[i] = acc / M[i][i];
    }
    out[c] = x[0];
  }
  return 1;
}

static inline void index_range(double xa, double h, double x0, double dx, int n, int &lo, int &hi)
{
  if (n == 1 || dx == 0.0) {
    lo = 0;
    hi = n - 1;
    return;
  }
  double a = (xa - h - x0) / dx, b = (xa + h - x0) / dx;
  if (a > b) std::swap(a, b);
  a = std::floor(a);
  b = std::ceil(b);
  lo = (a < 0.0) ? 0 : ((a > n - 1) ? n : (int) a);
  hi = (b > n - 1) ? n - 1 : ((b < 0.0) ? -1 : (int) b);
}

/* all points within H of one (image) position xa */

void ComputeSPHProbe::visit_image(const double *xa, double vol, const double *f)
{
  if (mode == LINE) {
    if (dl <= 0.0) {
      for (int p = 0; p < npoints; p++) add_point(p, xa, vol, f);
      return;
    }
    double t = 0.0, r2 = 0.0;
    for (int d = 0; d < 3; d++) {
      const double del = xa[d] - lx0[d];
      t += del * le[d];
      r2 += del * del;
    }
    const double perp2 = r2 - t * t;
    if (perp2 >= cut * cut) return;
    const double half = std::sqrt(cut * cut - std::fmax(perp2, 0.0));
    int lo, hi;
    index_range(t, half, 0.0, dl, npoints, lo, hi);
    for (int k = lo; k <= hi; k++) add_point(k, xa, vol, f);
  } else if (mode == GRID) {
    // index ranges shrunk to the sphere (disc) of radius H: z, then y within the slice, then x within the row
    int klo, khi;
    index_range(xa[2], cut, gx0[2], gd[2], gn[2], klo, khi);
    for (int k = klo; k <= khi; k++) {
      const double dz = pts[3 * (size_t) k * gn[0] * gn[1] + 2] - xa[2];
      const double remz = cutsq - dz * dz;
      if (remz <= 0.0) continue;
      int jlo, jhi;
      index_range(xa[1], std::sqrt(remz), gx0[1], gd[1], gn[1], jlo, jhi);
      for (int j = jlo; j <= jhi; j++) {
        const int row = (k * gn[1] + j) * gn[0];
        const double dy = pts[3 * (size_t) row + 1] - xa[1];
        const double remy = remz - dy * dy;
        if (remy <= 0.0) continue;
        int ilo, ihi;
        index_range(xa[0], std::sqrt(remy), gx0[0], gd[0], gn[0], ilo, ihi);
        for (int i = ilo; i <= ihi; i++) add_point(row + i, xa, vol, f);
      }
    }
  } else {
    int lo[3], hi[3];
    for (int d = 0; d < 3; d++) {
      lo[d] = (int) std::floor((xa[d] - cut - bmin[d]) / binsize[d]);
      hi[d] = (int) std::floor((xa[d] + cut - bmin[d]) / binsize[d]);
      if (lo[d] < 0) lo[d] = 0;
      if (hi[d] > nbin[d] - 1) hi[d] = nbin[d] - 1;
      if (lo[d] > hi[d]) return;
    }
    for (int k = lo[2]; k <= hi[2]; k++)
      for (int j = lo[1]; j <= hi[1]; j++)
        for (int i = lo[0]; i <= hi[0]; i++)
          for (int p = binhead[(k * nbin[1] + j) * nbin[0] + i]; p >= 0; p = binnext[p])
            add_point(p, xa, vol, f);
  }
}

/* ---------------------------------------------------------------------- */

void ComputeSPHProbe::compute_array()
{
  invoked_array = update->ntimestep;

  double **x = atom->x;
  double **v = atom->v;
  double *rho = atom->rho;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int dim = domain->dimension;
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, (dim == 3) ? domain->zperiodic : 0};
  const double *prd = domain->prd;

  cutsq = cut * cut;
  inv_cut = 1.0 / cut;
  wnorm = lucy_w(0.0, cut, dim);    // C / H^dim, the normalisation of sph/taitwater
  const size_t ns = (size_t) nsum * npoints;
  for (size_t s = 0; s < ns; s++) sums[s] = 0.0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double xi[3] = {x[i][0], x[i][1], (dim == 3) ? x[i][2] : 0.0};
    // periodic images of atom i that can lie within H of the points' bounding box
    int nlo[3], nhi[3];
    bool skip = false;
    for (int d = 0; d < 3; d++) {
      if (periodic[d]) {
        nlo[d] = (int) std::ceil((bmin[d] - cut - xi[d]) / prd[d]);
        nhi[d] = (int) std::floor((bmax[d] + cut - xi[d]) / prd[d]);
      } else {
        nlo[d] = nhi[d] = 0;
        if (xi[d] <= bmin[d] - cut || xi[d] >= bmax[d] + cut) skip = true;
      }
      if (nlo[d] > nhi[d]) skip = true;
    }
    if (skip) continue;
    if (rho[i] <= 0.0) error->one(FLERR, "Compute sph/probe: atom {} has density {} <= 0", atom->tag[i], rho[i]);
    const double vol = mass[type[i]] / rho[i];
    const double ratio = rho[i] / rho0;
    const double r2 = ratio * ratio;
    const double f[5] = {v[i][0], v[i][1], v[i][2], rho[i], B * (r2 * r2 * r2 * ratio - 1.0)};
    double xa[3];
    for (int a = nlo[0]; a <= nhi[0]; a++) {
      xa[0] = xi[0] + a * prd[0];
      for (int b = nlo[1]; b <= nhi[1]; b++) {
        xa[1] = xi[1] + b * prd[1];
        for (int c = nlo[2]; c <= nhi[2]; c++) {
          xa[2] = xi[2] + c * prd[2];
          visit_image(xa, vol, f);
        }
      }
    }
  }

  MPI_Allreduce(sums, sumall, (int) ns, MPI_DOUBLE, MPI_SUM, world);

  for (int p = 0; p < npoints; p++) {
    const double *s = sumall + (size_t) nsum * p;
    double *row = array[p];
    const double S = s[0];
    for (int c = 0; c < 5; c++) row[3 + c] = (S > 0.0) ? s[1 + c] / S : 0.0;
    double fit[5];
    if (linear && S > 0.0 && s[6] >= dim + 2 && solve_linear(s, dim, fit))
      for (int c = 0; c < 5; c++) row[3 + c] = fit[c];
    row[8] = S;
    row[9] = s[6];
  }
}

double ComputeSPHProbe::memory_usage()
{
  return (double) npoints * (NCOL + 2 * nsum + 3) * sizeof(double) +
      (double) (binhead.size() + binnext.size()) * sizeof(int);
}
