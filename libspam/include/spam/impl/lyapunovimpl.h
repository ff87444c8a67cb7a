/* lyapunov/: tangent vectors integrated with the state by the same TS, their re-orthonormalisation and the
   Lyapunov exponents (seed section 9).

   The K tangent vectors are module-owned per-particle slots of the state field "u" (the layout's tangent,
   ntangent: K records of 2 dim + 1 reals each, after the ledgers and the integrator's history), so that they
   migrate, are sorted and integrate with their particles. Their rates d delta/dt = J(u) delta come from the
   linearised pair passes (jvp.c, -spam_lyapunov_jvp exact, the default) or from the model's RHS (tangent.c,
   -spam_lyapunov_jvp fd: a centred directional difference, two RHS evaluations per vector); the base state's
   RHS is evaluated last there, so that everything the RHS leaves behind (records, densities, pair table, stage
   scales) belongs to the base state. Components outside phase space stay zero: all of a wall particle's (its
   state is prescribed) and an atom's e. After every -spam_lyapunov_every steps the vectors are
   re-orthonormalised by CholeskyQR2 across ranks (one reduction of a K x K Gram matrix per pass), and the
   logarithms of R's diagonal are summed from -spam_lyapunov_transient on. */
#ifndef SPAM_LYAPUNOVIMPL_H
#define SPAM_LYAPUNOVIMPL_H

#include <spam.h>
#include <spam/impl/statsimpl.h>
#include <spam/impl/monitorimpl.h>

typedef enum {
  SPAM_LYAPUNOV_JVP_FD = 0, /* centred directional difference of the RHS */
  SPAM_LYAPUNOV_JVP_EXACT   /* the linearised pair passes (jvp.c), the default */
} SpamLyapunovJVP;

typedef struct _p_SpamLyapunov *SpamLyapunov;

struct _p_SpamLyapunov {
  /* options */
  PetscInt        K;         /* tangent vectors (0: off) */
  PetscInt        every;     /* steps between re-orthonormalisations */
  PetscReal       transient; /* time discarded before the sums start */
  SpamLyapunovJVP jvp;
  PetscReal       fd_eps;   /* relative step of the directional difference */
  PetscReal       zero_tol; /* |lambda| < zero_tol lambda_max counts as vanishing */

  /* set-up */
  PetscInt   nphase;            /* phase-space dimension: 2 dim + 1 per smoothed particle, 2 dim per atom, 0 per wall */
  PetscInt   off;               /* first tangent slot of a particle's state */
  PetscBool  adaptive;          /* the TS adapts its step: the tangent slots are kept out of its error norm */
  PetscInt64 generation;        /* of the layout when the tolerance vectors were made */
  char       compress_why[256]; /* empty when the compression rate is available; else why not */
  PetscReal  compress_factor;   /* tr J = compress_factor d/dt sum_i ln rho_i (inviscid, P/rho^2 = e/rho or e-free) */
  char       trace_why[256];    /* empty when the pair sweep of trace.c forms tr J; else why not */
  PetscBool  trace_check;       /* -spam_lyapunov_trace_check: the sweep against a difference of the RHS at the start */

  /* work of the tangent RHS */
  PetscInt   cap;
  PetscReal *up, *fp, *fm, *rate; /* perturbed states and their rates (stride nstate); tangent rates */
  PetscInt64 jvp_evals;           /* fd: RHS evaluations of perturbed states; exact: linearised products (one a vector) */
  PetscReal  jvp_seconds;         /* wall time of the products alone (the base state's RHS excluded) */
  PetscInt   jcap;                /* exact, for owned particles and ghosts: K tangent records (nvar), K (d rho, d(P/rho^2), d kT), */
  PetscReal *tan;                 /* K linearised gradients (owned only) and K linearised fluxes sigma/rho^2, Q/rho^2 (nflux) */
  PetscReal *dd, *dgrad, *dflux;
  PetscBool  jvp_check;     /* test hook: the exact product against the centred difference at every RHS evaluation */
  PetscReal  jvp_check_err; /* ... the largest |J delta - fd| / |J delta| over the vectors and the evaluations */

  /* sums, from t_start on */
  PetscBool  started;
  PetscReal  t_start, t_last, S_start, S_last; /* S: sum_i ln rho_i at the renormalisations (compression) */
  PetscReal *sum;                              /* [K] sum of ln R_kk */
  PetscReal *G, *R1, *R2;                      /* [K x K] Gram matrix and the two passes' factors */
  PetscInt   nrenorm;                          /* renormalisations since the start */
  PetscInt   steps;                            /* steps since the vectors were made */
  SpamStats  first, total, compress;           /* per-interval local exponent of vector 1, of the sum, compression */
  PetscReal  tr_prev, tr_t, tr_int, tr_total;  /* the sweep's tr J at the last step and its time; its trapezoid integral
                                                  since the last renormalisation, and from the start to it */
  SpamStats  trace;                            /* per-interval mean of the sweep's tr J */

  /* series of the running exponents for the JSON summary: every stride-th renormalisation, at most cap_series */
  PetscInt   nseries, cap_series, stride;
  PetscReal *series_t, *series; /* [cap_series], [cap_series x K] */
};

PETSC_INTERN PetscErrorCode SpamLyapunovSetFromOptions(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamLyapunovGetStateSlots(SpamSim, PetscInt *);
PETSC_INTERN PetscErrorCode SpamLyapunovSetUp(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovStart(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovPreStep(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovPostStep(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovRHSFunction(TS, PetscReal, Vec, Vec, void *);
PETSC_INTERN PetscErrorCode SpamLyapunovJVPCheck(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovJVPExact(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamLyapunovOrthonormalize(SpamSim, PetscReal[], PetscReal[]);
PETSC_INTERN SpamLyapunov   SpamSimLyapunov(SpamSim);
PETSC_INTERN PetscErrorCode SpamLyapunovDestroy(SpamLyapunov *);
PETSC_INTERN PetscErrorCode SpamLyapunovTraceAvailable(SpamSim, char[], size_t);
PETSC_INTERN PetscErrorCode SpamLyapunovTrace(SpamSim, const PetscReal[], PetscReal[], PetscReal *);
PETSC_INTERN PetscErrorCode SpamLyapunovTraceCheck(SpamSim, PetscReal[]);

#endif
