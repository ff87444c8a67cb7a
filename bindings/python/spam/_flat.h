/* The flat C interface of spam for cffi: an opaque handle, int return codes, plain C types.
   cffi cannot parse PETSc's headers, so this header is the whole contract; _flat.c includes it too,
   so the compiler checks the implementation against it and against spam.h (cffi API mode).

   Every function returns 0 on success or a PETSc error code; after a failure spam_last_error()
   gives PETSc's message. Functions marked "collective" must be called on every rank of
   PETSC_COMM_WORLD in the same order. No macros and no #include here: cffi's cdef reads it. */

typedef struct spam_sim spam_sim;

/* PETSc lifecycle. spam_initialize starts PETSc (PetscInitialize with argv) unless it is running
   already, e.g. started by petsc4py; then argv options go into the global database. spam_finalize
   calls PetscFinalize only if spam_initialize started PETSc. */
int spam_initialize(int argc, char **argv);
int spam_finalize(void);
/* PETSc's printing to stdout goes through Python's sys.stdout (on = 1, the package's default) or straight to the
   C stdout (on = 0). */
int spam_print_through_python(int on);
int spam_petsc_state(int *initialized, int *finalized, int *started_by_spam);
int spam_comm_world(int *rank, int *size);
/* any = 1 on every rank when flag is nonzero on some rank (collective, PETSC_COMM_WORLD). */
int spam_comm_any(int flag, int *any);

/* The message of the last failed call (empty after a success); returns that call's error code. */
int spam_last_error(char *message, int len);

/* Bytes PETSc has allocated now; 0 unless PETSc runs with -malloc_debug. */
int spam_memory_usage(double *bytes);

/* The value of an option ("" for a flag) in a simulation's database, or in the global one
   when sim is NULL; found is 0 when the option is not set. */
int spam_option_get(spam_sim *sim, const char *name, char *value, int len, int *found);

/* A simulation owns a private options database: a copy of the global one at creation, then the
   files and strings inserted here (later insertions win). Destroying it frees the database, so
   nothing leaks into the next simulation. */
int spam_sim_create(spam_sim **sim);                               /* collective */
int spam_sim_insert_options_file(spam_sim *sim, const char *file); /* collective */
int spam_sim_insert_options(spam_sim *sim, const char *options);
/* SpamSimSetParticles: this rank's particles for -spam_scene particles (x, n x dim; v, e, id, type, group may be
   NULL for their defaults), before set-up. */
int spam_sim_set_particles(spam_sim *sim, int dim, int n, const double *x, const double *v, const double *e, const long long *id, const int *type, const int *group); /* collective */
int spam_sim_set_from_options(spam_sim *sim);                                                                                                                         /* collective */
/* SpamSimSetState: new positions, velocities, internal energies (each may be NULL: kept) of every particle, by
   id (NULL: 0 .. n-1), read on rank 0; after set-up. */
int spam_sim_set_state(spam_sim *sim, int n, const long long *id, const double *x, const double *v, const double *e); /* collective */
int spam_sim_setup(spam_sim *sim);                                                                                    /* collective */
int spam_sim_step(spam_sim *sim, int nsteps);                                                                         /* collective */
int spam_sim_solve(spam_sim *sim);                                                                                    /* collective */
int spam_sim_destroy(spam_sim **sim);                                                                                 /* collective */
int spam_sim_view(spam_sim *sim);                                                                                     /* collective, stdout */
int spam_sim_view_figures(spam_sim *sim);                                                                             /* collective, stdout */

/* Space-separated names of options in the simulation's database that nothing has read; free the
   string with spam_free. */
int spam_sim_unused_options(spam_sim *sim, char **names);
/* Before set-up: set-up then stops with an error naming those of NAMES (space-separated, the options given
   directly) that nothing read, as -spam_unused says (error, warn, ignore). */
int spam_sim_check_unused(spam_sim *sim, const char *names);
int spam_free(void *p);

int spam_sim_get_sizes(spam_sim *sim, int *dim, int *nlocal, int *nglobal);
int spam_sim_get_time(spam_sim *sim, double *time, int *step);
int spam_sim_get_time_step(spam_sim *sim, double *dt);

/* The owned particles' state: particle p at u[p*stride], positions [0,dim), velocities
   [dim,2dim), specific internal energy at 2dim. Borrowed swarm memory, valid until the next
   step (a step may migrate particles and move or resize it) and until destroy. */
int spam_sim_get_state(spam_sim *sim, const double **u, int *nlocal, int *stride, int *dim);

/* Copies of per-particle data into caller arrays of n = nlocal entries. */
int spam_sim_get_density(spam_sim *sim, double *rho, int n); /* collective */
int spam_sim_get_ids(spam_sim *sim, long long *ids, int n);
int spam_sim_get_types(spam_sim *sim, int *types, int n);

/* kinetic, internal, potential, total, momentum x, y, z: totals over all ranks. */
int spam_sim_get_energies(spam_sim *sim, double out[7]);                                                             /* collective */
int spam_sim_get_cost(spam_sim *sim, double *wall_seconds, long long *rhs_evaluations, long long *pair_evaluations); /* collective */

int spam_sim_get_figure(spam_sim *sim, const char *name, double *value, int *found);
int spam_sim_set_figure(spam_sim *sim, const char *name, double value);

/* The JSON summary (SpamSimGetSummary: made in memory on rank 0 and broadcast): every rank gets the text. Free it
   with spam_free. */
int spam_sim_summary(spam_sim *sim, char **json); /* collective */

/* SpamSimWrite: the present state as a one-frame HDF5 file with its XDMF sidecar. */
int spam_sim_write(spam_sim *sim, const char *file); /* collective */

/* SpamSimCheckpoint: the whole state as an HDF5 checkpoint, for -spam_restart (Simulation(restart=...)). */
int spam_sim_checkpoint(spam_sim *sim, const char *file); /* collective */

/* Borrowed PETSc objects (TS, DMSwarm, solution Vec), as pointers for petsc4py. */
int spam_sim_get_handles(spam_sim *sim, void **ts, void **swarm, void **solution);

/* PetscObjectCompose(carrier, name, object): lets petsc4py wrap a C object by querying the carrier. */
int spam_object_compose(void *carrier, const char *name, void *object);
