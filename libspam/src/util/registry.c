/* The names of a registry for messages: "a, b or c" (or "a, b and c"), in the order of registration. */
#include <spam/impl/utilimpl.h>

/* The names of list that filter keeps (all of them without a filter), joined by ", " and the last by " conj ",
   into buf (truncated at len; "none" when no name is kept). A filter's error (a type that cannot be made
   outside a run) counts as a type without the capability: the list is written for a message about something
   else, whose error it must not replace. */
PetscErrorCode SpamRegistryNamesFiltered(PetscFunctionList list, SpamRegistryFilterFn filter, const char conj[], char buf[], size_t len)
{
  const char **names;
  int          n, nkept = 0;

  PetscFunctionBegin;
  PetscCheck(len > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "No room for the names of a registry");
  buf[0] = 0;
  PetscCall(PetscFunctionListGet(list, &names, &n)); /* n counts the closing NULL */
  for (int k = 0; k < n; k++) {
    PetscBool keep = PETSC_TRUE;

    if (!names[k] || !names[k][0]) continue;
    if (filter) {
      PetscErrorCode ierr;

      PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
      ierr = (*filter)(names[k], &keep);
      PetscCall(PetscPopErrorHandler());
      if (ierr) keep = PETSC_FALSE;
    }
    if (keep) names[nkept++] = names[k];
  }
  for (int k = 0; k < nkept; k++) {
    if (k) {
      PetscCall(PetscStrlcat(buf, k == nkept - 1 ? " " : ", ", len));
      if (k == nkept - 1) {
        PetscCall(PetscStrlcat(buf, conj, len));
        PetscCall(PetscStrlcat(buf, " ", len));
      }
    }
    PetscCall(PetscStrlcat(buf, names[k], len));
  }
  if (!nkept) PetscCall(PetscStrncpy(buf, "none", len));
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

/* Every name of list: "lucy, cusp or monaghan" with conj "or". */
PetscErrorCode SpamRegistryNames(PetscFunctionList list, const char conj[], char buf[], size_t len)
{
  PetscFunctionBegin;
  PetscCall(SpamRegistryNamesFiltered(list, NULL, conj, buf, len));
  PetscFunctionReturn(0);
}
