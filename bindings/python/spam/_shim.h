/* The cdef cffi sees besides spam.h's own declarations (which _build.py extracts from spam.h at build time).
   cffi cannot parse PETSc's headers, so the PETSc types spam.h uses are declared here the way cffi can check
   them in API mode: integer types of the size the compiler finds, opaque handles as pointers to incomplete
   structs (PETSc's own spelling, so the compiler checks them too). No macros and no #include: cffi reads it. */

typedef int... PetscErrorCode;
typedef int... PetscInt; /* 32 or 64 bits, as PETSc was configured (PETSC_USE_64BIT_INDICES) */
typedef int... PetscInt64;
typedef double PetscReal; /* spam needs a real, double-precision PETSc */
typedef double PetscLogDouble;
typedef enum {
  PETSC_FALSE,
  PETSC_TRUE
} PetscBool;

typedef struct _p_PetscObject  *PetscObject;
typedef struct _n_PetscOptions *PetscOptions;
typedef struct _p_PetscViewer  *PetscViewer;
typedef struct _p_TS           *TS;
typedef struct _p_DM           *DM;
typedef struct _p_Vec          *Vec;
typedef struct _p_SpamSim      *SpamSim;

typedef struct {
  PetscReal kinetic, internal, potential, total;
  PetscReal momentum[3];
  ...;
} SpamEnergies;

/* The few PETSc functions the package calls directly. */
PetscErrorCode PetscOptionsInsertString(PetscOptions, const char[]);
PetscErrorCode PetscObjectCompose(PetscObject, const char[], PetscObject);
PetscErrorCode PetscMallocGetCurrentUsage(PetscLogDouble *);
PetscErrorCode TSGetTimeStep(TS, PetscReal *);
PetscErrorCode PetscViewerFlush(PetscViewer);

/* ---- the shim (_shim.c): what Python cannot do directly ---- */

/* Error capture. Every PETSc or spam call from Python is bracketed: spam_py_begin pushes an error handler that
   records PETSc's first message (options: the database whose option a bad value's message should name, or
   NULL), spam_py_end pops it and returns the call's code; spam_last_error gives the message (empty after a
   success) and returns that code. Both fail (nonzero, with a message) if PETSc is not running. */
int spam_py_begin(PetscOptions options);
int spam_py_end(int ierr);
int spam_last_error(char *message, int len);

/* PETSc lifecycle. spam_initialize starts PETSc (SpamInitialize on a copy of argv it owns until spam_finalize)
   unless it is running already, e.g. started by petsc4py; then argv options go into the global database.
   spam_finalize calls PetscFinalize only if spam_initialize started PETSc. */
int spam_initialize(int argc, char **argv);
int spam_finalize(void);
/* PETSc's printing to stdout goes through Python's sys.stdout (on = 1) or straight to the C stdout (on = 0). */
int spam_print_through_python(int on);
int spam_petsc_state(int *initialized, int *finalized, int *started_by_spam);

/* PETSc-style (call between spam_py_begin and spam_py_end). The communicator is PETSC_COMM_WORLD. */
PetscErrorCode SpamPyCommWorld(int *rank, int *size);
PetscErrorCode SpamPyCommAny(int flag, int *any); /* collective: any = 1 everywhere if flag on some rank */
/* Collective gathers on PETSC_COMM_WORLD for sim.snapshot() and spam.gather(): counts[r] = rank r's n, on every
   rank; then every rank's n reals concatenated in rank order (counts[] as the first call gave), on every rank. */
PetscErrorCode SpamPyAllgatherCounts(int n, int *counts);
PetscErrorCode SpamPyAllgatherReals(const PetscReal *send, int n, PetscReal *recv, const int *counts);
/* A simulation on PETSC_COMM_WORLD with a private options database, a copy of the global one (collective);
   destroy frees both, the database after the simulation. */
PetscErrorCode SpamPySimCreate(SpamSim *sim, PetscOptions *options);
PetscErrorCode SpamPySimDestroy(SpamSim *sim, PetscOptions *options);
/* The value of an option ("" for a flag) in a database (NULL: the global one); found false when not set. */
PetscErrorCode SpamPyOptionGet(PetscOptions options, const char *name, char *value, size_t len, PetscBool *found);
/* Space-separated names of the options in the database nothing has read; free with SpamPyFree. */
PetscErrorCode SpamPyOptionsUnused(PetscOptions options, char **names);
PetscErrorCode SpamPyFree(void *p);                     /* PetscFree */
PetscErrorCode SpamPyStdoutViewer(PetscViewer *viewer); /* PETSC_VIEWER_STDOUT_WORLD */
void           SpamPyFlushStdout(void);                 /* C stdout (fflush), best effort */
