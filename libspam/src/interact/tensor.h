/* Small tensors of the pair functions: the dimension bound and the storage of symmetric tensors. */
#ifndef SPAM_INTERACT_TENSOR_H
#define SPAM_INTERACT_TENSOR_H

#include <petscsys.h>

#define SPAM_MAX_DIM 3

/* Index of the symmetric tensor component (a, b) in dim(dim+1)/2 storage: diagonal first, then xy, xz, yz. */
static inline PetscInt SpamSymIndex(PetscInt dim, PetscInt a, PetscInt b)
{
  if (a == b) return a;
  if (a > b) {
    PetscInt t = a;
    a          = b;
    b          = t;
  }
  return dim + (a == 0 ? b - 1 : (dim == 3 ? 2 : 0));
}

#endif
