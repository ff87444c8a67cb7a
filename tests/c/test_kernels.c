/* Each weight function integrates to one in 1, 2 and 3 dimensions (Gauss-Legendre quadrature, exact for the
   piecewise polynomials, at two ranges), w' matches a central difference of w, and the 2D constants are the
   seed's: c_L = 5/pi, c_C = 10/pi, c_M = 40/(7 pi). */
#include <spam/impl/kernelimpl.h>

static const char help[] = "Kernel normalization and derivative test.\n";

/* 10-point Gauss-Legendre on [a, b]: exact for polynomials of degree 19. */
static PetscReal Quad(SpamKernel k, PetscInt dim, PetscReal a, PetscReal b)
{
  static const PetscReal x[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244, 0.8650633666889845, 0.9739065285171717};
  static const PetscReal w[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820, 0.1494513491505806, 0.0666713443086881};
  PetscReal              sum = 0.0, mid = 0.5 * (a + b), half = 0.5 * (b - a);

  for (int s = -1; s <= 1; s += 2)
    for (int i = 0; i < 5; i++) {
      PetscReal r = mid + s * half * x[i], wr, dwr, jac;
      SpamKernelEvaluate(k, r, &wr, &dwr);
      jac = dim == 1 ? 2.0 : dim == 2 ? 2.0 * PETSC_PI * r : 4.0 * PETSC_PI * r * r;
      sum += half * w[i] * jac * wr;
    }
  return sum;
}

int main(int argc, char **argv)
{
  const char *types[3]   = {"lucy", "cusp", "monaghan"};
  PetscReal   c2[3]      = {5.0 / PETSC_PI, 10.0 / PETSC_PI, 40.0 / (7.0 * PETSC_PI)};
  PetscReal   ranges[2]  = {1.0, 2.5};
  PetscReal   worst_norm = 0.0, worst_deriv = 0.0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  for (PetscInt t = 0; t < 3; t++) {
    for (PetscInt dim = 1; dim <= 3; dim++) {
      for (PetscInt ir = 0; ir < 2; ir++) {
        SpamKernel k;
        PetscReal  h = ranges[ir], total = 0.0;
        PetscCall(SpamKernelCreate(types[t], dim, h, &k));
        /* panels split at h/2, where Monaghan's spline changes form */
        for (PetscInt panel = 0; panel < 8; panel++) total += Quad(k, dim, panel * h / 8.0, (panel + 1) * h / 8.0);
        worst_norm = PetscMax(worst_norm, PetscAbsReal(total - 1.0));
        PetscCheck(PetscAbsReal(total - 1.0) <= 1e-12, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s in %" PetscInt_FMT "D, h = %g integrates to %.16g", types[t], dim, (double)h, (double)total);
        for (PetscInt s = 1; s < 40; s++) {
          PetscReal r = s * h / 40.0 + 1e-3 * h, eps = 1e-6 * h, wp, wm, w, dw, dummy, fd;
          SpamKernelEvaluate(k, r, &w, &dw);
          SpamKernelEvaluate(k, r + eps, &wp, &dummy);
          SpamKernelEvaluate(k, r - eps, &wm, &dummy);
          fd          = (wp - wm) / (2.0 * eps);
          worst_deriv = PetscMax(worst_deriv, PetscAbsReal(fd - dw) / (k->dwscale));
          PetscCheck(PetscAbsReal(fd - dw) <= 1e-7 * k->dwscale, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s w'(%g) = %g but the central difference gives %g", types[t], (double)r, (double)dw, (double)fd);
        }
        {
          PetscReal w, dw;
          SpamKernelEvaluate(k, h, &w, &dw);
          PetscCheck(w == 0.0 && dw == 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s does not vanish at its range", types[t]);
        }
        if (dim == 2) PetscCheck(PetscAbsReal(k->cnorm[2] - c2[t]) <= 1e-15, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%s 2D constant %g is not the seed's", types[t], (double)k->cnorm[2]);
        PetscCall(SpamKernelDestroy(&k));
      }
    }
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "kernels: worst normalization error %.3e, worst derivative error %.3e (relative to c/h^(d+1))\n", (double)worst_norm, (double)worst_deriv));
  PetscCall(PetscFinalize());
  return 0;
}
