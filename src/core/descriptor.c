/* descriptor.c - names shared by descriptor tables. */
#include "dmf/descriptor.h"

const char *const dmf_onoff_names[] = {"off", "on", NULL};
