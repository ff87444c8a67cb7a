/* Energy per particle of a homogeneously deformed lattice, its change under simple shear, the shear modulus
   and the virial pressure: the "energy change induced by a small shear strain" of seed section 6.1. */
#include <spam/impl/analysisimpl.h>

/* Smallest singular value of F: |F R| >= smin |R|. */
static PetscReal SigmaMin(const PetscReal F[4])
{
  PetscReal p = F[0] * F[0] + F[2] * F[2], q = F[0] * F[1] + F[2] * F[3], s = F[1] * F[1] + F[3] * F[3];
  PetscReal lam = 0.5 * (p + s) - PetscSqrtReal(0.25 * (p - s) * (p - s) + q * q);

  return lam > 0.0 ? PetscSqrtReal(lam) : 0.0;
}

/* A lattice sum reaching every R with |R| < h or |F R| < h. */
static PetscErrorCode DeformedSumCreate(const char kernel[], const char lattice[], PetscReal h, const PetscReal F[4], SpamLatticeSum *s)
{
  PetscReal smin = SigmaMin(F);

  PetscFunctionBegin;
  PetscCheck(smin > 1e-3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Deformation gradient F = {%g, %g, %g, %g} is (nearly) singular", (double)F[0], (double)F[1], (double)F[2], (double)F[3]);
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h / PetscMin(1.0, smin) * (1.0 + 1e-12), s));
  PetscFunctionReturn(0);
}

/* E(F) and E(F) - E(I), the latter bond by bond so that no large E0 cancels. */
static void DeformedEnergy(const SpamLatticeSum *s, const PetscReal F[4], PetscReal *e0, PetscReal *e, PetscReal *de)
{
  PetscReal sum0 = 0.0, sum = 0.0, dsum = 0.0;

  for (PetscInt p = 0; p < s->n; p++) {
    PetscReal x = s->R[2 * p], y = s->R[2 * p + 1], fx = F[0] * x + F[1] * y, fy = F[2] * x + F[3] * y;
    PetscReal w0, w, dw;

    SpamKernelEvaluate(s->k, PetscSqrtReal(x * x + y * y), &w0, &dw);
    SpamKernelEvaluate(s->k, PetscSqrtReal(fx * fx + fy * fy), &w, &dw);
    sum0 += w0;
    sum += w;
    dsum += w - w0;
  }
  if (e0) *e0 = 0.5 * sum0;
  if (e) *e = 0.5 * sum;
  if (de) *de = 0.5 * dsum;
}

PetscErrorCode SpamLatticeEnergy(const char kernel[], const char lattice[], PetscReal h, const PetscReal F[4], PetscReal *e)
{
  SpamLatticeSum s;

  PetscFunctionBegin;
  PetscCall(DeformedSumCreate(kernel, lattice, h, F, &s));
  DeformedEnergy(&s, F, NULL, e, NULL);
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeShearEnergyRotated(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscReal theta, PetscReal *e0, PetscReal *de)
{
  SpamLatticeSum s;
  PetscReal      t[2] = {PetscCosReal(theta), PetscSinReal(theta)}, n[2] = {-t[1], t[0]}, F[4];

  PetscFunctionBegin;
  PetscCheck(PetscAbsReal(strain) < 1.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The shear strain (-strain) must be small, |strain| < 1, got %g", (double)strain);
  /* F = I + strain t n^T */
  F[0] = 1.0 + strain * t[0] * n[0];
  F[1] = strain * t[0] * n[1];
  F[2] = strain * t[1] * n[0];
  F[3] = 1.0 + strain * t[1] * n[1];
  PetscCall(DeformedSumCreate(kernel, lattice, h, F, &s));
  DeformedEnergy(&s, F, e0, NULL, de);
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeShearEnergy(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscReal *e0, PetscReal *de)
{
  PetscFunctionBegin;
  PetscCall(SpamLatticeShearEnergyRotated(kernel, lattice, h, strain, 0.0, e0, de));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticeShearModulus(const char kernel[], const char lattice[], PetscReal h, PetscReal theta, PetscReal *G)
{
  SpamLatticeSum s;
  PetscReal      t[2] = {PetscCosReal(theta), PetscSinReal(theta)}, n[2] = {-t[1], t[0]}, sum = 0.0;

  PetscFunctionBegin;
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h, &s));
  for (PetscInt p = 0; p < s.n; p++) {
    PetscReal x = s.R[2 * p], y = s.R[2 * p + 1], r = PetscSqrtReal(x * x + y * y), tr = t[0] * x + t[1] * y, nr = n[0] * x + n[1] * y;
    PetscReal w, dw, d2w;

    SpamLatticeSumKernel(&s, r, &w, &dw, &d2w);
    sum += (d2w - dw / r) * tr * tr * nr * nr / (r * r) + (dw / r) * nr * nr;
  }
  *G = 0.5 * sum;
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLatticePressure(const char kernel[], const char lattice[], PetscReal h, PetscReal *P)
{
  SpamLatticeSum s;
  PetscReal      sum = 0.0;

  PetscFunctionBegin;
  PetscCall(SpamLatticeSumCreate(kernel, lattice, h, h, &s));
  for (PetscInt p = 0; p < s.n; p++) {
    PetscReal r = PetscSqrtReal(s.R[2 * p] * s.R[2 * p] + s.R[2 * p + 1] * s.R[2 * p + 1]), w, dw;

    SpamKernelEvaluate(s.k, r, &w, &dw);
    sum += dw * r;
  }
  *P = -0.25 * sum;
  PetscCall(SpamLatticeSumDestroy(&s));
  PetscFunctionReturn(0);
}
