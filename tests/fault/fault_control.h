/* fault_control.h - the test's side of the failure-injection hooks
 * (fault_alloc.c): arm a failure, count calls, list the call sites reached. */
#ifndef ISOCAST_FAULT_CONTROL_H
#define ISOCAST_FAULT_CONTROL_H

#include <stdint.h>

/* Starts a run: counters to zero; the fail_at-th hooked call (1-based, counted
 * over all threads) fails, 0: none does. */
void     fault_arm(uint64_t fail_at);
/* Hooked calls made since fault_arm (allocations and thread starts). */
uint64_t fault_calls(void);
/* Blocks allocated through the hooks and not freed yet (all runs). */
int64_t  fault_live(void);
/* The site whose call was made to fail in this run, -1 if none was. */
int      fault_injected_site(void);

/* Call sites: every distinct file:line (and function) that reached a hook. */
int         fault_num_sites(void);
const char *fault_site_name(int site);   /* "pool.c:59 isocast__pool_create malloc" */
uint64_t    fault_site_calls(int site);

#endif
