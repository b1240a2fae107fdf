/* clock.c - the monotonic clock (not moved by changes of the system time). */
#include <time.h>
#include "dmf/clock.h"

double dmf_clock_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
