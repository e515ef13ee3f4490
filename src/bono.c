/* bono.c - placeholder until written. */
#include "isocast_internal.h"
