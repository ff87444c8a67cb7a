/* Quasi-harmonic phonons of a lattice with pair potential phi = w (unit mass): the "more-complete (Fourier)
   analysis" of seed section 6.1. D(k) = sum_R Phi(R) (1 - cos k.R), Phi = w'' e e^T + (w'/r)(I - e e^T). */
#include <spam/impl/analysisimpl.h>

/* The force-constant matrices Phi(R) = {xx, xy, yy} of every neighbour, and sum 2 (|w''| + |w'|/r). */
static PetscErrorCode ForceConstants(const SpamLatticeSum *s, PetscReal **phi, PetscReal *scale)
{
  PetscFunctionBegin;
  PetscCall(PetscMalloc1(3 * s->n + 1, phi));
  *scale = 0.0;
  for (PetscInt p = 0; p < s->n; p++) {
    PetscReal x = s->R[2 * p], y = s->R[2 * p + 1], r = PetscSqrtReal(x * x + y * y), ex = x / r, ey = y / r;
    PetscReal w, dw, d2w, t;

    SpamLatticeSumKernel(s, r, &w, &dw, &d2w);
    t                 = dw / r;
    (*phi)[3 * p]     = d2w * ex * ex + t * (1.0 - ex * ex);
    (*phi)[3 * p + 1] = (d2w - t) * ex * ey;
    (*phi)[3 * p + 2] = d2w * ey * ey + t * (1.0 - ey * ey);
    *scale += 2.0 * (PetscAbsReal(d2w) + PetscAbsReal(t));
  }
  PetscFunctionReturn(0);
}

/* 1 - cos x = 2 sin^2(x/2), without cancellation at small k. */
static void Assemble(const SpamLatticeSum *s, const PetscReal *phi, const PetscReal k[2], PetscReal D[4])
{
  D[0] = D[1] = D[2] = D[3] = 0.0;
  for (PetscInt p = 0; p < s->n; p++) {
    PetscReal sn = PetscSinReal(0.5 * (k[0] * s->R[2 * p] + k[1] * s->R[2 * p + 1])), c = 2.0 * sn * sn;

    D[0] += phi[3 * p] * c;
    D[1] += phi[3 * p + 1] * c;
    D[3] += phi[3 * p + 2] * c;
  }
  D[2] = D[1];
}

static PetscReal SmallestEigenvalue(const PetscReal D[4])
{
  PetscReal m = 0.5 * (D[0] + D[3]), d = 0.5 * (D[0] - D[3]);

  return m - PetscSqrtReal(d * d + D[1] * D[1]);
}

/* The shortest k + G over reciprocal lattice vectors G: the image of k in the first Brillouin zone. */
static void ReduceToZone(const SpamLatticeSum *s, const PetscReal k[2], PetscReal kz[2])
{
  PetscReal c1   = PetscFloorReal((k[0] * s->a[0] + k[1] * s->a[1]) / (2.0 * PETSC_PI) + 0.5);
  PetscReal c2   = PetscFloorReal((k[0] * s->a[2] + k[1] * s->a[3]) / (2.0 * PETSC_PI) + 0.5);
  PetscReal best = PETSC_MAX_REAL;

  for (PetscInt i = -1; i <= 1; i++)
    for (PetscInt j = -1; j <= 1; j++) {
      PetscReal x = k[0] - (c1 + i) * s->b[0] - (c2 + j) * s->b[2], y = k[1] - (c1 + i) * s->b[1] - (c2 + j) * s->b[3];

      if (x * x + y * y < best - 1e-14) {
        best  = x * x + y * y;
        kz[0] = x, kz[1] = y;
      }
    }
}

PetscErrorCode SpamLatticeDynamicalMatrix(const char kernel[], const char lattice[], PetscReal h, const PetscReal k[2], PetscReal D[4])
{
  SpamLatticeSum s;
  PetscReal     *phi, scale;

  PetscFunctionBegin;
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h, &s));
  PetscCall(ForceConstants(&s, &phi, &scale));
  Assemble(&s, phi, k, D);
  PetscCall(PetscFree(phi));
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeDispersionScaled(const char kernel[], const char lattice[], PetscReal h, PetscInt nk, PetscReal *omega2_min, PetscReal kmin[2], PetscReal *scale)
{
  SpamLatticeSum s;
  PetscReal     *phi, best = PETSC_MAX_REAL, kbest[2] = {0.0, 0.0};

  PetscFunctionBegin;
  PetscCheck(nk >= 2, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The Brillouin-zone grid needs nk >= 2 points a side (-nk), got %" PetscInt_FMT, nk);
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h, &s));
  PetscCall(ForceConstants(&s, &phi, scale));
  for (PetscInt i = 0; i < nk; i++)
    for (PetscInt j = 0; j < nk; j++) {
      PetscReal k[2], D[4], lam;

      if (i == 0 && j == 0) continue;
      k[0] = ((PetscReal)i * s.b[0] + (PetscReal)j * s.b[2]) / nk;
      k[1] = ((PetscReal)i * s.b[1] + (PetscReal)j * s.b[3]) / nk;
      Assemble(&s, phi, k, D);
      lam = SmallestEigenvalue(D);
      if (lam < best) {
        best     = lam;
        kbest[0] = k[0], kbest[1] = k[1];
      }
    }
  *omega2_min = best;
  ReduceToZone(&s, kbest, kmin);
  PetscCall(PetscFree(phi));
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeDispersion(const char kernel[], const char lattice[], PetscReal h, PetscInt nk, PetscReal *omega2_min, PetscReal kmin[2])
{
  PetscReal scale;

  PetscFunctionBegin;
  PetscCall(SpamLatticeDispersionScaled(kernel, lattice, h, nk, omega2_min, kmin, &scale));
  PetscFunctionReturn(0);
}
