/* cmd_slurm.c - `sweep ... slurm DIR [submit]` and `sweep status ID`: a
 * sweep as a Slurm job array and the merge job after it. */
#include <string.h>
#include "cli.h"

int sweep_slurm(dmf_session *S, const dmf_sweep_spec *spec, const dmf_sweep_record *rec, const char *dir,
                int submit)
{
    (void)spec; (void)rec; (void)dir; (void)submit;
    return cli_error(S, "sweep: slurm is not written yet");
}

int sweep_status(dmf_session *S, int argc, char **argv)
{
    (void)argc; (void)argv;
    return cli_error(S, "sweep status: not written yet");
}
