/* The two 2D lattices at unit density, the lattice vectors within a radius, and w'' of a weight function. */
#include <spam/impl/analysisimpl.h>
#include <spam/impl/utilimpl.h>

const char *const SpamStabilityVerdicts[] = {"neutral", "stable", "unstable"};

static PetscErrorCode LatticeLookup(const char lattice[], PetscReal a[4], PetscReal b[4], PetscReal *bond)
{
  PetscBool square, triangular;
  PetscReal det;

  PetscFunctionBegin;
  PetscCheck(lattice, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "No lattice given: use square or triangular");
  PetscCall(PetscStrcmp(lattice, "square", &square));
  PetscCall(PetscStrcmp(lattice, "triangular", &triangular));
  PetscCheck(square || triangular, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown lattice %s: use square or triangular", lattice);
  if (square) {
    a[0] = 1.0, a[1] = 0.0, a[2] = 0.0, a[3] = 1.0;
    *bond = 0.5 * PETSC_PI;
  } else {
    PetscReal s = PetscSqrtReal(2.0 / PetscSqrtReal(3.0)); /* spacing for unit area per particle */

    a[0] = s, a[1] = 0.0, a[2] = 0.5 * s, a[3] = 0.5 * PetscSqrtReal(3.0) * s;
    *bond = PETSC_PI / 3.0;
  }
  /* b = 2 pi A^{-T}, A = [a1 a2] by columns */
  det  = a[0] * a[3] - a[1] * a[2];
  b[0] = 2.0 * PETSC_PI * a[3] / det;
  b[1] = -2.0 * PETSC_PI * a[2] / det;
  b[2] = -2.0 * PETSC_PI * a[1] / det;
  b[3] = 2.0 * PETSC_PI * a[0] / det;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeGetBasis(const char lattice[], PetscReal a[4], PetscReal b[4])
{
  PetscReal bond;

  PetscFunctionBegin;
  PetscCall(LatticeLookup(lattice, a, b, &bond));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeGetBondAngle(const char lattice[], PetscReal *bond)
{
  PetscReal a[4], b[4];

  PetscFunctionBegin;
  PetscCall(LatticeLookup(lattice, a, b, bond));
  PetscFunctionReturn(0);
}

/* Calls fn for every R = i a1 + j a2 != 0 with |R| < rmax: |i| <= |b1| rmax / 2 pi since i = b1.R / 2 pi. */
static PetscErrorCode LatticeVectors(const PetscReal a[4], const PetscReal b[4], PetscReal rmax, PetscInt *n, PetscReal *R)
{
  PetscReal nb1 = PetscSqrtReal(b[0] * b[0] + b[1] * b[1]), nb2 = PetscSqrtReal(b[2] * b[2] + b[3] * b[3]);
  PetscInt  imax, jmax, count = 0;

  PetscFunctionBegin;
  PetscCheck(rmax * PetscMax(nb1, nb2) / (2.0 * PETSC_PI) < 1e4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Lattice sum radius %g is too large (range h or strain too large)", (double)rmax);
  imax = (PetscInt)PetscCeilReal(rmax * nb1 / (2.0 * PETSC_PI)) + 1;
  jmax = (PetscInt)PetscCeilReal(rmax * nb2 / (2.0 * PETSC_PI)) + 1;
  for (PetscInt i = -imax; i <= imax; i++)
    for (PetscInt j = -jmax; j <= jmax; j++) {
      PetscReal x = i * a[0] + j * a[2], y = i * a[1] + j * a[3];

      if ((i == 0 && j == 0) || x * x + y * y >= rmax * rmax) continue;
      if (R) R[2 * count] = x, R[2 * count + 1] = y;
      count++;
    }
  *n = count;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeNeighbours(const char lattice[], PetscReal h, PetscInt *n)
{
  PetscReal a[4], b[4], bond;

  PetscFunctionBegin;
  PetscCheck(h > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The range h of the weight function must be positive, got %g", (double)h);
  PetscCall(LatticeLookup(lattice, a, b, &bond));
  PetscCall(LatticeVectors(a, b, h, n, NULL));
  PetscFunctionReturn(0);
}

/* d^2 f / dq^2 of the unit-range shapes of lucy.c, cusp.c and monaghan.c (tests/c/test_lattice_stability.c
   checks each against a difference of the kernel's own f'). */
static PetscReal LucyD2(PetscReal q)
{
  return 12.0 * (1.0 - q) * (3.0 * q - 1.0);
}
static PetscReal CuspD2(PetscReal q)
{
  return 6.0 * (1.0 - q);
}
static PetscReal MonaghanD2(PetscReal q)
{
  return q < 0.5 ? -12.0 + 36.0 * q : 12.0 * (1.0 - q);
}

PetscErrorCode SpamLatticeSumCreate(const char kernel[], const char lattice[], PetscReal h, PetscReal rmax, SpamLatticeSum *s)
{
  static const char   *names[3] = {"lucy", "cusp", "monaghan"};
  static SpamShapeD2Fn d2[3]    = {LucyD2, CuspD2, MonaghanD2};

  PetscFunctionBegin;
  if (!kernel) {
    char names[512];
    PetscCall(SpamKernelRegisterAll());
    PetscCall(SpamRegistryNames(SpamKernelList, "or", names, sizeof(names)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "No weight function given: use %s", names);
  }
  PetscCheck(h > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The range h of the weight function must be positive, got %g", (double)h);
  PetscCheck(rmax >= h, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Lattice sum radius %g is shorter than the range h = %g", (double)rmax, (double)h);
  PetscCall(PetscMemzero(s, sizeof(*s)));
  PetscCall(LatticeLookup(lattice, s->a, s->b, &s->bond));
  PetscCall(SpamKernelCreate(kernel, 2, h, &s->k));
  for (PetscInt t = 0; t < 3; t++) {
    PetscBool same;

    PetscCall(PetscStrcmp(kernel, names[t], &same));
    if (same) s->d2shape = d2[t];
  }
  s->h = h;
  PetscCall(LatticeVectors(s->a, s->b, rmax, &s->n, NULL));
  PetscCall(PetscMalloc1(2 * s->n + 1, &s->R));
  PetscCall(LatticeVectors(s->a, s->b, rmax, &s->n, s->R));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeSumDestroy(SpamLatticeSum *s)
{
  PetscFunctionBegin;
  PetscCall(SpamKernelDestroy(&s->k));
  PetscCall(PetscFree(s->R));
  s->n = 0;
  PetscFunctionReturn(0);
}

void SpamLatticeSumKernel(const SpamLatticeSum *s, PetscReal r, PetscReal *w, PetscReal *dw, PetscReal *d2w)
{
  SpamKernelEvaluate(s->k, r, w, dw);
  if (r >= s->h) {
    *d2w = 0.0;
  } else if (s->d2shape) {
    *d2w = s->k->dwscale * s->k->invh * s->d2shape(r * s->k->invh);
  } else {
    /* w' is piecewise cubic or less for the usual splines: these stencils are then exact up to rounding,
       ~1.5 eps |w'| / delta; near the range edge the stencil stays inside the support */
    PetscReal delta = 1e-4 * s->h, g[4], dummy;
    PetscReal sgn   = r + 2.0 * delta < s->h ? 0.0 : -1.0;

    if (sgn == 0.0 && r - 2.0 * delta <= 0.0) sgn = 1.0;
    if (sgn == 0.0) {
      SpamKernelEvaluate(s->k, r + 2.0 * delta, &dummy, &g[0]);
      SpamKernelEvaluate(s->k, r + delta, &dummy, &g[1]);
      SpamKernelEvaluate(s->k, r - delta, &dummy, &g[2]);
      SpamKernelEvaluate(s->k, r - 2.0 * delta, &dummy, &g[3]);
      *d2w = (-g[0] + 8.0 * g[1] - 8.0 * g[2] + g[3]) / (12.0 * delta);
    } else {
      for (PetscInt m = 1; m <= 3; m++) SpamKernelEvaluate(s->k, r + sgn * m * delta, &dummy, &g[m]);
      *d2w = sgn * (-11.0 * *dw + 18.0 * g[1] - 9.0 * g[2] + 2.0 * g[3]) / (6.0 * delta);
    }
  }
}
