/* Weight functions w(r) of finite range h, normalized in 1, 2 and 3 dimensions.
   A kernel knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_KERNELIMPL_H
#define SPAM_KERNELIMPL_H

#include <petscsys.h>
#include <petscviewer.h>
#include <spam/types.h>

/* The built-in shapes, inline so that the pair loops need no indirect call; a kernel registered from
   outside sets SPAM_KERNEL_CUSTOM and its shape function. */
typedef enum {
  SPAM_KERNEL_CUSTOM = 0,
  SPAM_KERNEL_LUCY,
  SPAM_KERNEL_CUSP,
  SPAM_KERNEL_MONAGHAN
} SpamKernelKind;

static inline void SpamShapeLucy(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  PetscReal a = 1.0 - q;

  *f    = (1.0 + 3.0 * q) * a * a * a;
  *dfdq = -12.0 * q * a * a;
}

static inline void SpamShapeCusp(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  PetscReal a = 1.0 - q;

  *f    = a * a * a;
  *dfdq = -3.0 * a * a;
}

static inline void SpamShapeMonaghan(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  if (q < 0.5) {
    *f    = 1.0 - 6.0 * q * q + 6.0 * q * q * q;
    *dfdq = -12.0 * q + 18.0 * q * q;
  } else {
    PetscReal a = 1.0 - q;

    *f    = 2.0 * a * a * a;
    *dfdq = -6.0 * a * a;
  }
}

struct _p_SpamKernel {
  char              type[64];
  SpamKernelKind    kind;
  PetscInt          dim;
  PetscReal         h;
  PetscReal         cnorm[4]; /* normalization c of the unit-range shape, by dimension */
  SpamKernelShapeFn shape;
  /* derived in SpamKernelSetUp */
  PetscReal         invh, wscale, dwscale; /* c / h^d and c / h^(d+1) */
};

PETSC_EXTERN PetscFunctionList SpamKernelList;
PETSC_EXTERN PetscErrorCode    SpamKernelRegister(const char[], PetscErrorCode (*)(SpamKernel));
PETSC_EXTERN PetscErrorCode    SpamKernelRegisterAll(void);
PETSC_EXTERN PetscErrorCode    SpamKernelCreate(const char[], PetscInt, PetscReal, SpamKernel *);
PETSC_EXTERN PetscErrorCode    SpamKernelDestroy(SpamKernel *);
PETSC_EXTERN PetscErrorCode    SpamKernelView(SpamKernel, PetscViewer);
PETSC_INTERN PetscErrorCode    SpamKernelTypeHasSecond(const char[], PetscBool *);
PETSC_INTERN PetscErrorCode    SpamKernelFinalizePackage(void);

PETSC_EXTERN PetscErrorCode SpamKernelCreate_Lucy(SpamKernel);
PETSC_EXTERN PetscErrorCode SpamKernelCreate_Cusp(SpamKernel);
PETSC_EXTERN PetscErrorCode SpamKernelCreate_Monaghan(SpamKernel);

/* w(r) and w'(r) = dw/dr for range h in the kernel's dimension. */
static inline void SpamKernelEvaluate(const struct _p_SpamKernel *k, PetscReal r, PetscReal *w, PetscReal *dw)
{
  PetscReal q = r * k->invh, f, dfdq;

  if (q >= 1.0) {
    *w  = 0.0;
    *dw = 0.0;
    return;
  }
  switch (k->kind) {
  case SPAM_KERNEL_LUCY: SpamShapeLucy(q, &f, &dfdq); break;
  case SPAM_KERNEL_CUSP: SpamShapeCusp(q, &f, &dfdq); break;
  case SPAM_KERNEL_MONAGHAN: SpamShapeMonaghan(q, &f, &dfdq); break;
  default: k->shape(q, &f, &dfdq);
  }
  *w  = k->wscale * f;
  *dw = k->dwscale * dfdq;
}

/* w''(r) of a built-in shape (for the linearised forces of the tangent dynamics); a custom shape has none
   (SpamKernelHasSecond). The built-in shapes' w'' is continuous, also at Monaghan's q = 1/2 and at q = 1. */
static inline PetscBool SpamKernelHasSecond(const struct _p_SpamKernel *k)
{
  return (PetscBool)(k->kind != SPAM_KERNEL_CUSTOM);
}

static inline PetscReal SpamKernelSecond(const struct _p_SpamKernel *k, PetscReal r)
{
  PetscReal q = r * k->invh, a = 1.0 - q, f2;

  if (q >= 1.0) return 0.0;
  switch (k->kind) {
  case SPAM_KERNEL_LUCY: f2 = -12.0 * a * (1.0 - 3.0 * q); break;
  case SPAM_KERNEL_CUSP: f2 = 6.0 * a; break;
  case SPAM_KERNEL_MONAGHAN: f2 = q < 0.5 ? -12.0 + 36.0 * q : 12.0 * a; break;
  default: return 0.0;
  }
  return k->dwscale * k->invh * f2;
}

/* The same without a branch on the range for the built-in shapes, which vanish with their slope at q = 1:
   q is clamped there instead. Pair loops over candidates half of which lie out of range use it. */
static inline void SpamKernelEvaluateClamped(const struct _p_SpamKernel *k, PetscReal r, PetscReal *w, PetscReal *dw)
{
  PetscReal q = PetscMin(r * k->invh, 1.0), f, dfdq;

  switch (k->kind) {
  case SPAM_KERNEL_LUCY: SpamShapeLucy(q, &f, &dfdq); break;
  case SPAM_KERNEL_CUSP: SpamShapeCusp(q, &f, &dfdq); break;
  case SPAM_KERNEL_MONAGHAN: SpamShapeMonaghan(q, &f, &dfdq); break;
  default: SpamKernelEvaluate(k, r, w, dw); return;
  }
  *w  = k->wscale * f;
  *dw = k->dwscale * dfdq;
}

#endif
