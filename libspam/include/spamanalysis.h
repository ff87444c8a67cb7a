/* spam analysis: lattice shear stability of smoothed particles (seed section 6.1).

   The isomorphism of seed section 5: a homogeneous smoothed-particle fluid at constant pressure moves like
   molecular dynamics with the pair potential phi = w, the weight function. So a lattice of smoothed particles
   resists shear exactly as a crystal with potential w does, and the crystal's elastic constants and
   quasi-harmonic phonons tell whether a regular arrangement of smoothed particles is a spurious solid.
   (With the isentropic fluid P = rho^2/2 the isomorphism is exact for every motion, so the phonons below are
   then the fluid's exact linear spectrum.)

   Conventions, for every function here:
   - Two-dimensional lattices at unit number density (one particle per unit area), unit mass:
       "square"      a1 = (1, 0),  a2 = (0, 1)
       "triangular"  a1 = (a, 0),  a2 = (a/2, a sqrt(3)/2),  a = sqrt(2/sqrt(3)) = 1.0746...
   - kernel is a registered weight function ("lucy", "cusp", "monaghan") of range h, normalized in 2D, so
     w_h(r) = w_1(r/h) / h^2 and w = 0 for r >= h. A lattice vector R is a neighbour when |R| < h.
   - Energy per particle E = (1/2) sum_{R != 0} w(|R|), summed exactly over every lattice vector in range.
   - A homogeneous deformation with gradient F (row-major 2x2, F = {Fxx, Fxy, Fyx, Fyy}) maps R to F R.
   - Simple shear of amount gamma with slip direction t = (cos theta, sin theta) and normal n = (-sin theta,
     cos theta): F = I + gamma t n^T. theta = 0 is x' = x + gamma y, the seed's eps_xy. Simple shear preserves
     area exactly, so the energy change is the shear energy alone; it is a rotation times an area-preserving
     pure shear with axes at theta -+ 45 degrees. (The pure shear x' = x(1 + s/2), y' = y(1 - s/2) is not used:
     it changes the area by s^2/4, and the lattice's pressure P times that change is of the same order s^2 as
     the shear energy.)
   - The two orientations reported: theta = 0 (slip along a nearest-neighbour bond) and theta = half the bond
     angle (45 degrees square, 30 degrees triangular: slip between bonds). For the square lattice these give the
     two independent shear moduli (C66 and (C11 - C12)/2 with pressure corrections), and every other
     orientation interpolates, G(theta) = G(0) cos^2 2 theta + G(45) sin^2 2 theta; the triangular lattice is
     isotropic, G(theta) = G(0) for all theta.
   - Shear modulus G(theta) = d^2 E / d gamma^2 at gamma = 0, per particle (= per unit area):
       G = (1/2) sum_R [ (w'' - w'/r) (t.R)^2 (n.R)^2 / r^2 + (w'/r) (n.R)^2 ],   r = |R|,
     so the energy change is dE = G gamma^2 / 2 + O(gamma^4), and G = C_Born - P with the virial pressure
     P = -(1/4) sum_R w'(r) r (Wallace's stress-corrected stability coefficient).
   - Dynamical matrix (unit mass), a 2x2 symmetric matrix D = {Dxx, Dxy, Dyx, Dyy}:
       D(k) = sum_{R != 0} [ w'' e e^T + (w'/r) (I - e e^T) ] (1 - cos k.R),   e = R / r,
     whose eigenvalues are omega^2. For small k = kappa n the transverse branch is omega^2 = G(theta) kappa^2.
   - w'' comes from the weight function's piecewise-polynomial shape, exactly, for lucy, cusp and monaghan
     (Monaghan's spline is C^2, so its join at q = 1/2 is harmless); for any other registered kernel from a
     five-point central difference of w' with step 1e-4 h (one-sided near the range edge), exact for piecewise
     cubic w' up to rounding of ~1e-12 relative to c/h^4. */
#ifndef SPAMANALYSIS_H
#define SPAMANALYSIS_H

#include <petscsys.h>

typedef enum {
  SPAM_STABILITY_NEUTRAL  = 0, /* no neighbours in range (or a change below rounding): no resistance at all */
  SPAM_STABILITY_STABLE   = 1, /* the energy rises (positive moduli), or no omega^2 < 0: a spurious solid */
  SPAM_STABILITY_UNSTABLE = 2  /* the energy falls for some shear, or some omega^2 < 0 */
} SpamStabilityVerdict;
PETSC_EXTERN const char *const SpamStabilityVerdicts[]; /* "neutral", "stable", "unstable" */

/* Everything the lattice-stability sweep reports for one (lattice, kernel, h). */
typedef struct {
  PetscInt             neighbours;    /* lattice vectors R != 0 with |R| < h */
  PetscReal            e0;            /* energy per particle (1/2) sum w(|R|) */
  PetscReal            pressure;      /* virial pressure -(1/4) sum w'(r) r */
  PetscReal            theta[2];      /* the two shear orientations: 0 and half the bond angle (radians) */
  PetscReal            strain;        /* the finite shear gamma used for de */
  PetscReal            de[2];         /* E(gamma) - E(0) for simple shear gamma at theta[0], theta[1] */
  PetscReal            modulus[2];    /* G(theta) = d^2E/dgamma^2 at gamma = 0, from w' and w'' */
  PetscReal            modulus_scale; /* (1/2) sum (|w''| r^2 + |w'| r) >= |G|: the tolerance's scale */
  SpamStabilityVerdict shear;         /* stable if de > 0 for both orientations, unstable if one is < 0 */
  PetscInt             nk;            /* the dispersion grid is nk x nk over the reciprocal cell */
  PetscReal            omega2_min;    /* smallest eigenvalue of D(k) over the grid, k = 0 excluded */
  PetscReal            kmin[2];       /* where, reduced to the first Brillouin zone */
  PetscReal            omega2_scale;  /* sum 2 (|w''| + |w'|/r) >= |omega^2| for every k */
  SpamStabilityVerdict dispersion;    /* unstable if omega2_min < -1e-12 omega2_scale */
} SpamLatticeStability;

/* Lattice geometry: a = {a1x, a1y, a2x, a2y}, b the reciprocal basis, a_i . b_j = 2 pi delta_ij. */
PETSC_EXTERN PetscErrorCode SpamLatticeGetBasis(const char lattice[], PetscReal a[4], PetscReal b[4]);
/* Angle between neighbouring nearest-neighbour bonds: pi/2 square, pi/3 triangular. */
PETSC_EXTERN PetscErrorCode SpamLatticeGetBondAngle(const char lattice[], PetscReal *);
PETSC_EXTERN PetscErrorCode SpamLatticeNeighbours(const char lattice[], PetscReal h, PetscInt *);

/* Energy per particle of the lattice deformed by F. */
PETSC_EXTERN PetscErrorCode SpamLatticeEnergy(const char kernel[], const char lattice[], PetscReal h, const PetscReal F[4], PetscReal *e);
/* E(0) and dE = E(gamma) - E(0) for simple shear x' = x + strain y (theta = 0). */
PETSC_EXTERN PetscErrorCode SpamLatticeShearEnergy(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscReal *e0, PetscReal *de);
/* The same for simple shear with slip direction at angle theta. dE is summed bond by bond, w(|FR|) - w(|R|),
   so it carries no cancellation against E0. */
PETSC_EXTERN PetscErrorCode SpamLatticeShearEnergyRotated(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscReal theta, PetscReal *e0, PetscReal *de);
/* G(theta) = d^2E/dgamma^2 at gamma = 0 (analytic lattice sum of w' and w''). */
PETSC_EXTERN PetscErrorCode SpamLatticeShearModulus(const char kernel[], const char lattice[], PetscReal h, PetscReal theta, PetscReal *G);
/* Virial pressure P = -(1/4) sum w'(r) r of the undeformed lattice. */
PETSC_EXTERN PetscErrorCode SpamLatticePressure(const char kernel[], const char lattice[], PetscReal h, PetscReal *P);

/* D(k) at one wave vector (1 - cos k.R evaluated as 2 sin^2(k.R/2), accurate at small k). */
PETSC_EXTERN PetscErrorCode SpamLatticeDynamicalMatrix(const char kernel[], const char lattice[], PetscReal h, const PetscReal k[2], PetscReal D[4]);
/* Smallest eigenvalue of D(k) over k = (i b1 + j b2)/nk, 0 <= i, j < nk, (i, j) != (0, 0) (the reciprocal cell,
   equivalent to the first Brillouin zone by periodicity), and where it is (reduced to the first zone). */
PETSC_EXTERN PetscErrorCode SpamLatticeDispersion(const char kernel[], const char lattice[], PetscReal h, PetscInt nk, PetscReal *omega2_min, PetscReal kmin[2]);

/* All of the above for one (lattice, kernel, h), with the verdicts. */
PETSC_EXTERN PetscErrorCode SpamLatticeStabilityCompute(const char kernel[], const char lattice[], PetscReal h, PetscReal strain, PetscInt nk, SpamLatticeStability *);

#endif
