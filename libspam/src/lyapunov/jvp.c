/* The exact Jacobian-vector product J(u) delta of the pair passes (-spam_lyapunov_jvp exact, the default), for
   all K tangent vectors at once, on the tables the base state's RHS leaves behind (pair table with w'/r, rho,
   P/rho^2 of owned particles and ghosts), driving the linearised pair functions of interact/ over the same pair
   table and rule table:
     tangent records of the ghosts                       SpamHaloRefreshBlock (K records of 2 dim + 1)
     d rho_i = sum_j m_j w'_ij/r_ij r_ij . (dx_i - dx_j)  the density pass's pairs (SpamIactDensityJVP)
     d(P/rho^2)_i = a_rho d rho_i + a_e de_i, d kT_i     the EOS's linear function and derivatives
     ghost d rho, d(P/rho^2), d kT                       SpamHaloRefreshBlock (3 K reals)
     d grad v, d grad T; d(sigma/rho^2), d(Q/rho^2)      viscous or conducting: the gradient pass's pairs
                                                         (SpamIactGradientsJVP), SpamIactStressJVP
     their ghosts'                                       SpamHaloRefreshBlock (K nflux reals)
     d(dx/dt) = dv; d(dv/dt), d(de/dt)                   the rates pass's pairs (SpamIactEulerRatesJVP,
                                                         SpamIactTransportRatesJVP, SpamIactPairForceJVP)
     per-particle parts                                  each term's ops.jvp (walls, atoms' e, body forces)
   Walls are neighbours of fixed state: their tangent components are zero, yet their density moves with their
   fluid neighbours, so their d rho and d(P/rho^2) enter their partners' rates. Each pair's geometry is formed
   once for all K vectors, so the product costs about one pair sweep per vector, not two RHS evaluations. */
#include <spam/impl/simimpl.h>
#include "../pairs/kinds.h"
#include <spam/impl/utilimpl.h>

/* Refuses, by name, what has no linearisation: a term without ops.jvp, an EOS without its linear function, a
   kernel or potential without a second derivative. Collective (the same decision on every rank). */
PetscErrorCode SpamLyapunovJVPCheck(SpamSim sim)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  const char *fd   = "use -spam_lyapunov_jvp fd (a centred directional difference of the RHS)";
  PetscBool   kpot = PETSC_FALSE;
  char        names[512];

  PetscFunctionBegin;
  for (PetscInt t = 0; t < sim->model.nterms; t++) PetscCheck(sim->model.terms[t]->ops.jvp, comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: the term %s provides no linearisation (ops.jvp): %s", sim->model.terms[t]->name, fd);
  if (sim->model.has_fluid) {
    if (!sim->model.eos->linear) {
      PetscCall(SpamRegistryNamesFiltered(SpamEOSList, SpamEOSTypeIsLinear, "and", names, sizeof(names)));
      SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_eos %s provides no linearisation (d(P/rho^2)/drho and d(P/rho^2)/de; the equations of state with one: %s): %s", sim->model.eos_type, names, fd);
    }
    if (!SpamKernelHasSecond(sim->model.kernel)) {
      PetscCall(SpamRegistryNamesFiltered(SpamKernelList, SpamKernelTypeHasSecond, "and", names, sizeof(names)));
      SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_kernel %s provides no second derivative (the weight functions with one: %s): %s", sim->model.kernel_type, names, fd);
    }
  }
  if (sim->model.has_atoms) {
    for (PetscInt a = 0; a < sim->model.rules.ntypes; a++)
      for (PetscInt b = a; b < sim->model.rules.ntypes; b++) {
        SpamPotential pot = SpamPairPotential(sim, a, b);
        if (!sim->model.type_present[a] || !sim->model.type_present[b] || sim->model.rules.kind[SPAM_PASS_RATES][a][b] != SPAM_PAIR_MD) continue;
        if (!pot || !pot->second) {
          PetscCall(SpamRegistryNamesFiltered(SpamPotentialList, SpamPotentialTypeHasSecond, "and", names, sizeof(names)));
          SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: the potential %s of the pair %s:%s provides no second derivative (the pair potentials with one: %s): %s", pot ? pot->type : "(none)", sim->model.rules.name[a], sim->model.rules.name[b], names, fd);
        }
        PetscCall(PetscStrcmp(pot->type, "kernel", &kpot));
        if (kpot && !SpamKernelHasSecond(sim->model.kernel)) {
          PetscCall(SpamRegistryNamesFiltered(SpamKernelList, SpamKernelTypeHasSecond, "and", names, sizeof(names)));
          SETERRQ(comm, PETSC_ERR_SUP, "-spam_lyapunov_jvp exact: -spam_potential kernel with -spam_kernel %s, which provides no second derivative (the weight functions with one: %s): %s", sim->model.kernel_type, names, fd);
        }
      }
  }
  PetscFunctionReturn(0);
}

/* d rho of the owned particles, then (d rho, d(P/rho^2), d kT) of owned particles and ghosts into ly->dd (3 K a
   particle). */
static PetscErrorCode DensityJVP(SpamSim sim, const PetscReal tan[])
{
  SpamLyapunov     ly = sim->lyap;
  SpamPairTable   *pt = &sim->stage.pairs;
  const PetscInt   K = ly->K, nv = sim->nvar, dim = sim->model.dim, n = sim->nown, *type = sim->stage.ptype;
  const PetscReal *x = sim->stage.rec, *tm = sim->model.type_mass, m = sim->model.mass;
  PetscReal       *dd = ly->dd;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(dd, n * K * 3));
  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt  i = pt->i[q], j = pt->j[q];
    PetscReal dx[SPAM_MAX_DIM], mi, mj;
    if (!SpamPairKindActive(&sim->model, SPAM_PASS_DENSITY, -1, type, i, j)) continue;
    for (PetscInt d = 0; d < dim; d++) dx[d] = x[i * nv + d] - x[j * nv + d];
    mj = sim->model.mass_typed ? tm[type[j]] : m; /* i's sum takes m_j, j's m_i */
    mi = sim->model.mass_typed ? tm[type[i]] : m;
    for (PetscInt k = 0; k < K; k++) {
      const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv];
      PetscReal        ddx[SPAM_MAX_DIM];
      for (PetscInt d = 0; d < dim; d++) ddx[d] = ti[d] - tj[d];
      dd[(i * K + k) * 3] += SpamIactDensityJVP(dim, mj, dx, pt->dwr[q], ddx);
      if (q < pt->nsym) dd[(j * K + k) * 3] += SpamIactDensityJVP(dim, mi, dx, pt->dwr[q], ddx);
    }
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscReal ar, ae, rho = sim->stage.aux[i * SPAM_NAUX + SPAM_AUX_RHO], e = x[i * nv + SPAM_E(dim)], dPdrho, dPde, dTdrho, dTde;
    sim->model.eos->linear(sim->model.eos, rho, e, &ar, &ae);
    sim->model.eos->derivatives(sim->model.eos, rho, e, &dPdrho, &dPde, &dTdrho, &dTde);
    for (PetscInt k = 0; k < K; k++) {
      PetscReal *di = &dd[(i * K + k) * 3], de = tan[(i * K + k) * nv + SPAM_E(dim)];
      di[1] = ar * di[0] + ae * de;
      di[2] = dTdrho * di[0] + dTde * de;
    }
  }
  PetscCall(SpamHaloRefreshBlock(sim, 3 * K, dd));
  PetscFunctionReturn(0);
}

/* Viscous or conducting: the linearised gradients of the owned particles, their linearised sigma/rho^2 and
   Q/rho^2 (delta P from the EOS's derivatives), and the ghosts'. */
static PetscErrorCode GradientsJVP(SpamSim sim, const PetscReal tan[])
{
  SpamLyapunov     ly = sim->lyap;
  SpamPairTable   *pt = &sim->stage.pairs;
  const PetscInt   K = ly->K, nv = sim->nvar, dim = sim->model.dim, n = sim->nown, ng = dim * dim + dim, nf = sim->model.nflux, *type = sim->stage.ptype;
  const PetscReal *x = sim->stage.rec, *aux = sim->stage.aux, *tm = sim->model.type_mass, m = sim->model.mass, *dd = ly->dd;
  PetscReal       *dgrad = ly->dgrad;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(dgrad, n * K * ng));
  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt         i = pt->i[q], j = pt->j[q];
    const PetscReal *ai = &aux[i * SPAM_NAUX], *aj = &aux[j * SPAM_NAUX];
    PetscReal        dx[SPAM_MAX_DIM], r2          = 0.0, r, d2wr, rhoij, mi, mj;
    if (!SpamPairKindActive(&sim->model, SPAM_PASS_GRADIENTS, -1, type, i, j)) continue;
    for (PetscInt d = 0; d < dim; d++) {
      dx[d] = x[i * nv + d] - x[j * nv + d];
      r2 += dx[d] * dx[d];
    }
    r     = PetscSqrtReal(r2);
    d2wr  = (SpamKernelSecond(sim->model.kernel, r) - pt->dwr[q]) / r2;
    rhoij = SpamIactPairDensity(sim->model.transport_params->rho_mean, ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO]);
    mj    = sim->model.mass_typed ? tm[type[j]] : m; /* i's sum takes m_j, j's m_i */
    mi    = sim->model.mass_typed ? tm[type[i]] : m;
    for (PetscInt k = 0; k < K; k++) {
      const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv], *di = &dd[(i * K + k) * 3], *dj = &dd[(j * K + k) * 3];
      PetscReal        ddx[SPAM_MAX_DIM], ddv[SPAM_MAX_DIM], g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], drhoij;
      for (PetscInt d = 0; d < dim; d++) {
        ddx[d] = ti[d] - tj[d];
        ddv[d] = ti[SPAM_V(dim) + d] - tj[SPAM_V(dim) + d];
      }
      drhoij = SpamIactPairDensityJVP(sim->model.transport_params->rho_mean, ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO], di[0], dj[0]);
      SpamIactGradientsJVP(dim, mj, dx, pt->dwr[q], d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], ai[SPAM_AUX_T], aj[SPAM_AUX_T], rhoij, ddx, ddv, di[2], dj[2], drhoij, g);
      for (PetscInt c = 0; c < ng; c++) dgrad[(i * K + k) * ng + c] += g[c];
      if (q < pt->nsym) {
        if (sim->model.mass_typed) SpamIactGradientsJVP(dim, mi, dx, pt->dwr[q], d2wr, &x[i * nv + SPAM_V(dim)], &x[j * nv + SPAM_V(dim)], ai[SPAM_AUX_T], aj[SPAM_AUX_T], rhoij, ddx, ddv, di[2], dj[2], drhoij, g);
        for (PetscInt c = 0; c < ng; c++) dgrad[(j * K + k) * ng + c] += g[c];
      }
    }
  }
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *a = &aux[i * SPAM_NAUX];
    PetscReal        dPdrho, dPde, dTdrho, dTde;
    sim->model.eos->derivatives(sim->model.eos, a[SPAM_AUX_RHO], x[i * nv + SPAM_E(dim)], &dPdrho, &dPde, &dTdrho, &dTde);
    for (PetscInt k = 0; k < K; k++) {
      PetscReal  drho = dd[(i * K + k) * 3], dP = dPdrho * drho + dPde * tan[(i * K + k) * nv + SPAM_E(dim)];
      PetscReal *fl = &ly->dflux[(i * K + k) * nf];
      SpamIactStressJVP(dim, sim->model.transport_params->eta, sim->model.transport_params->eta_v, sim->model.transport_params->kappa, a[SPAM_AUX_RHO], a[SPAM_AUX_P], &sim->stage.grad[i * ng], &dgrad[(i * K + k) * ng], drho, dP, fl, fl + sim->model.nsig);
    }
  }
  PetscCall(SpamHaloRefreshBlock(sim, K * nf, ly->dflux));
  PetscFunctionReturn(0);
}

/* One member's (self's) linearised pair rates for all K vectors, added to drate with fsign on the forces (+1 for
   i, -1 for j); other >= 0 (one mass) gives the partner -delta f and the same delta de in the same sweep. */
static inline void PairJVP(SpamSim sim, const PetscInt dim, PetscInt kind, PetscInt q, PetscInt i, PetscInt j, PetscInt self, PetscInt other, const PetscReal dx[], PetscReal r, PetscReal m_other, PetscReal invm_self, PetscReal fsign, const PetscReal tan[], PetscReal drate[])
{
  SpamLyapunov     ly    = sim->lyap;
  const SpamModel *model = &sim->model;
  const SpamStage *st    = &sim->stage;
  const PetscInt   K = ly->K, nv = 2 * dim + 1, nf = model->nflux;
  const PetscReal *dd = ly->dd;
  PetscReal        dwr, d2wr;

  SpamPairKindRatesJVPGeometry(model, st, kind, q, i, j, r, &dwr, &d2wr);
  for (PetscInt k = 0; k < K; k++) {
    const PetscReal *ti = &tan[(i * K + k) * nv], *tj = &tan[(j * K + k) * nv];
    const PetscReal *dfi = model->transport ? &ly->dflux[(i * K + k) * nf] : NULL, *dfj = model->transport ? &ly->dflux[(j * K + k) * nf] : NULL;
    PetscReal       *ds = &drate[(self * K + k) * nv];
    PetscReal        df[SPAM_MAX_DIM], dde = 0.0, dheat = 0.0;
    SpamPairKindRatesJVP(model, st, dim, kind, i, j, dx, dwr, d2wr, m_other, invm_self, ti, tj, dd[(i * K + k) * 3 + 1], dd[(j * K + k) * 3 + 1], dfi, dfj, df, &dde, &dheat);
    /* the heat goes from one member to the other: + for i, - for j, as fsign */
    for (PetscInt d = 0; d < dim; d++) ds[SPAM_V(dim) + d] += fsign * df[d];
    ds[SPAM_E(dim)] += dde + fsign * dheat;
    if (other >= 0) {
      PetscReal *dt = &drate[(other * K + k) * nv];
      for (PetscInt d = 0; d < dim; d++) dt[SPAM_V(dim) + d] -= fsign * df[d];
      dt[SPAM_E(dim)] += dde - fsign * dheat;
    }
  }
}

/* The linearised rates pass over the pair table, for a constant dim (compiled once per dimension, loops
   unrolled, as the RHS's own passes). */
static inline void RatesPairsJVP(SpamSim sim, const PetscInt dim, const PetscReal tan[], PetscReal rate[])
{
  SpamPairTable   *pt = &sim->stage.pairs;
  const PetscInt   nv = 2 * dim + 1, *type = sim->stage.ptype;
  const PetscReal *x = sim->stage.rec, *tm = sim->model.type_mass, m = sim->model.mass;

  for (PetscInt q = 0; q < pt->npairs; q++) {
    PetscInt  i = pt->i[q], j = pt->j[q], kind = SpamPairKindOf(&sim->model, SPAM_PASS_RATES, -1, type, i, j);
    PetscReal dx[SPAM_MAX_DIM], r2 = 0.0, r, mi, mj;
    if (kind == SPAM_PAIR_NONE) continue;
    for (PetscInt d = 0; d < dim; d++) {
      dx[d] = x[i * nv + d] - x[j * nv + d];
      r2 += dx[d] * dx[d];
    }
    r  = PetscSqrtReal(r2);
    mj = sim->model.mass_typed ? tm[type[j]] : m;
    mi = sim->model.mass_typed ? tm[type[i]] : m;
    if (!sim->model.mass_typed) PairJVP(sim, dim, kind, q, i, j, i, q < pt->nsym ? j : -1, dx, r, m, 1.0 / m, 1.0, tan, rate);
    else {
      PairJVP(sim, dim, kind, q, i, j, i, -1, dx, r, mj, 1.0 / mi, 1.0, tan, rate);
      if (q < pt->nsym) PairJVP(sim, dim, kind, q, i, j, j, -1, dx, r, mi, 1.0 / mj, -1.0, tan, rate);
    }
  }
}

/* rate[(p K + k) nv + c] = (J(u) delta_k) of owned particle p, component c, for the state u whose RHS was just
   evaluated (its tables are current). Collective (ghost refreshes). */
PetscErrorCode SpamLyapunovJVPExact(SpamSim sim, const PetscReal u[], PetscReal rate[])
{
  SpamLyapunov   ly = sim->lyap;
  const PetscInt K = ly->K, nv = sim->nvar, bs = sim->nstate, off = ly->off, dim = sim->model.dim, n = sim->nown, ntot = n + sim->halo.nghost, *type = sim->stage.ptype;
  PetscReal     *tan;

  PetscFunctionBegin;
  if (ly->jcap < ntot) {
    PetscInt ng = sim->model.transport ? dim * dim + dim : 0, nf = sim->model.transport ? sim->model.nflux : 0;
    PetscCall(PetscFree4(ly->tan, ly->dd, ly->dgrad, ly->dflux));
    ly->jcap = ntot + ntot / 4 + 1;
    PetscCall(PetscMalloc4(ly->jcap * K * nv, &ly->tan, ly->jcap * K * 3, &ly->dd, ly->jcap * K * ng, &ly->dgrad, ly->jcap * K * nf, &ly->dflux));
  }
  tan = ly->tan;
  /* the owned tangent records (walls and atoms' e are outside phase space: zero), then the ghosts' */
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscBool out             = (PetscBool)(SpamTypeClass(sim, type[p]) == SPAM_TYPE_WALL || (SpamTypeClass(sim, type[p]) == SPAM_TYPE_ATOM && c == SPAM_E(dim)));
        tan[(p * K + k) * nv + c] = out ? 0.0 : u[p * bs + off + k * nv + c];
      }
  PetscCall(SpamHaloRefreshBlock(sim, K * nv, tan));
  if (sim->model.has_fluid) PetscCall(DensityJVP(sim, tan));
  else PetscCall(PetscArrayzero(ly->dd, ntot * K * 3));
  if (sim->model.transport) PetscCall(GradientsJVP(sim, tan));

  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++) {
      PetscReal *rp = &rate[(p * K + k) * nv];
      for (PetscInt d = 0; d < dim; d++) {
        rp[SPAM_X(dim) + d] = tan[(p * K + k) * nv + SPAM_V(dim) + d];
        rp[SPAM_V(dim) + d] = 0.0;
      }
      rp[SPAM_E(dim)] = 0.0;
    }
  if (dim == 2) RatesPairsJVP(sim, 2, tan, rate);
  else if (dim == 3) RatesPairsJVP(sim, 3, tan, rate);
  else RatesPairsJVP(sim, 1, tan, rate);
  for (PetscInt t = 0; t < sim->model.nterms; t++) PetscCall((*sim->model.terms[t]->ops.jvp)(sim->model.terms[t], sim, K, tan, rate));
  ly->jvp_evals += K;                             /* one linearised product per vector */
  sim->pair_evals += K * sim->stage.pairs.npairs; /* and its pair work, beside the RHS's */
  PetscFunctionReturn(0);
}
