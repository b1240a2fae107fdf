/* clock.h - wall time for progress, live plots and timeouts. */
#ifndef DMF_CLOCK_H
#define DMF_CLOCK_H

/* Seconds on the monotonic clock (an arbitrary origin). */
double dmf_clock_seconds(void);

#endif
