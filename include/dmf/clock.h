/* clock.h - wall-clock seconds for timing and throttling. */
#ifndef DMF_CLOCK_H
#define DMF_CLOCK_H

/* Seconds on the monotonic clock: only differences mean anything. */
double dmf_clock_seconds(void);

#endif
