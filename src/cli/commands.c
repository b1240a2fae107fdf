/* commands.c - the one command table: dispatch, argument counts, `help`,
 * tab completion and the man page's command list all read it. */
#include <string.h>
#include <unistd.h>
#include "cli.h"

static int cmd_source(dmf_session *S, int argc, char **argv)
{
    (void)argc;
    return session_run_file(S, argv[1]);
}

static int cmd_echo(dmf_session *S, int argc, char **argv)
{
    (void)S;
    for (int i = 1; i < argc; i++) printf("%s%s", i > 1 ? " " : "", argv[i]);
    putchar('\n');
    return CMD_OK;
}

static int cmd_quit(dmf_session *S, int argc, char **argv)
{
    (void)S; (void)argc; (void)argv;
    return CMD_QUIT;
}

static const char *const object_subs[] = {"new", "copy", "use", "list", "show", "delete", NULL};
static const char *const save_subs[] = {"vehicle", "case", NULL};
static const char *const load_subs[] = {"vehicle", "case", "run", NULL};
static const char *const db_subs[] = {"open", "close", "info", "schema", "delete", "export",
                                      "vacuum", "merge", NULL};

/* A command's completion rules (dmf_comp_rule in cli.h), with the row that ends them. */
#define COMPLETE(...) ((const dmf_comp_rule[]){__VA_ARGS__, {NULL, COMP_NONE, NULL}})
#define OBJECT_COMPLETES(names)                                                          \
    COMPLETE({"^", COMP_SUB, NULL}, {"^list", COMP_NONE, "saved"}, {"^new", COMP_NONE, NULL}, \
             {"^*", names, NULL}) /* use, show, delete NAME; copy FROM */

const dmf_command dmf_commands[] = {
    {"vehicle", object_subs, 1, 3, cmd_vehicle,
     "vehicle new NAME | copy FROM NAME | use NAME | list [saved] | show [NAME] | delete NAME",
     "define, select and list vehicles",
     "A vehicle holds the mass, inertia, geometry, option-1 reference condition and "
     "stability derivatives. `new` starts from defaults and makes it current; `copy` "
     "duplicates one; `use` selects one; `delete` removes one that is not in use. `list` "
     "lists the session's (* marks the current one), `list saved` those saved in the "
     "database with `save vehicle` and when (`load vehicle NAME` loads one); without a "
     "database file it says so and creates none.",
     OBJECT_COMPLETES(COMP_VEHICLE)},
    {"case", object_subs, 1, 3, cmd_case,
     "case new NAME | copy FROM NAME | use NAME | list [saved] | show [NAME] | delete NAME",
     "define, select and list flight cases",
     "A case holds the aerodynamic model, the stepper, the time step, the end time, "
     "gravity and the initial state. Subcommands as for `vehicle`.",
     OBJECT_COMPLETES(COMP_CASE)},
    {"set", NULL, 2, -1, cmd_set, "set NAME VALUE [UNIT]",
     "set a parameter of the current vehicle, case or session",
     "Angles are in degrees unless followed by another angle unit (`set init.theta 0.1 rad`), "
     "rates in deg/s unless another rate (rad/s, rpm). Any unit of the parameter's quantity "
     "is converted with udunits2's factors (kt, ft, ft/min, nmi, mph, lb, slug, lbf, "
     "`set Ix 4 slug ft^2`: blanks need no quotes; g is standard gravity on an acceleration) "
     "and the converted value is said on stderr; a unit of another quantity is an error. "
     "The decimal separator is a point. "
     "Dimensional derivatives take `auto` to go back to the computed value. "
     "`help parameters` lists every parameter with its unit and range.",
     COMPLETE({"^", COMP_PARAM, NULL}, {"^*", COMP_VALUE, NULL})},
    {"show", NULL, 0, -1, cmd_show,
     "show NAME|PATTERN... | all | vehicle | case | state | quat | rotation | euler | forces | "
     "coeffs | derivatives",
     "show parameters, the current state, loads or derivatives",
     "`show NAME` prints parameters with their units; a PATTERN (`show store.*`, `show flap.*`; "
     "shell wildcards) every parameter it matches; `show all` every parameter; `show store.*` "
     "and `show settings` also say which of store.dt and store.every decides what a run keeps; "
     "`show state` the state vector U of eq. 2.32; `show quat`, `show rotation` (R of "
     "eq. 2.15, inertial to body), `show euler`; `show forces` the aerodynamic loads in "
     "inertial and body axes; `show coeffs` CL, CD, CM, CXI, CZI; `show derivatives` the "
     "non-dimensional and dimensional option-1 derivatives.",
     COMPLETE({"", COMP_PARAM, "all vehicle case settings state quat rotation euler forces coeffs "
                       "derivatives"})},
    {"run", NULL, 0, DMF_ARGS_MAX, cmd_run,
     "run [continue] [TIME [s]] | run [continue] until COND [max TIME] | run show ID",
     "advance the simulation by TIME, or up to the case's tend; or show a stored run",
     "A run longer than about a second shows a progress bar on a terminal (watched lines "
     "print above it), and so does a long set-up of the aero model (64 x 64 uvlm panels: "
     "about 30 s); Ctrl-C stops the run and keeps what was computed, or cancels the set-up "
     "(at the prompt the session goes on; a script stops there with exit status 130); "
     "SIGTERM and SIGHUP too, then the program exits with 128 + the signal. A diverging "
     "run stops with the time and step. "
     "`run until COND [max TIME]` stops after the first step at which COND holds (at once if it "
     "holds already), else after TIME (without max: at tend): COND compares expressions of "
     "variables in their units (deg, deg/s) with < <= > >= == !=, joined by and/or, as in `run "
     "until z < 0 or abs(phi) > 60 max 200`; the run is stored with the status stopped and the "
     "condition. With stop.ground on (the default) a run stops, with the status ground, at the "
     "first step below z = 0 unless its case starts below it (init.z < 0); the default case "
     "starts at z = 0 and so stops as it falls (`set init.z` gives it an altitude). "
     "With store.runs on, the run is stored while it goes on (one sample per store.dt of "
     "flight, or every store.every-th step, and the last), every half second of wall time "
     "and after each run or step, until `reset` starts a new one (so does making another "
     "vehicle or case current: a run belongs to one of each); a line on stderr says what "
     "was stored (not with -q). "
     "After a `set` that changed the current vehicle or case while a run is in progress, "
     "`run` refuses and names what changed: `reset` starts again from the case's initial "
     "state with the changes, `run continue` goes on with the run as it began (the changes "
     "still wait for `reset`); setting a value back, or to what it is, changes nothing. "
     "Before the first step an edit applies at once; settings (store.*, plot.*) never stop a run. "
     "`run show ID` prints a stored run: its record, metrics and parameter snapshot.",
     COMPLETE({"^", COMP_NONE, "continue show until"}, {"^show", COMP_RUN_ID, NULL},
              {"^continue", COMP_NONE, "until"}, {"max", COMP_NONE, NULL}, {"until", COMP_VAR, NULL},
              {"^until *", COMP_NONE, "max"}, {"", COMP_VAR, "and or max"})},
    {"step", NULL, 0, 2, cmd_step, "step [continue] [N]",
     "advance the simulation by N steps (default 1)",
     "Takes N time steps of the case's stepper and prints the watched variables. After an "
     "edit of the run's vehicle or case it refuses as `run` does; `step continue` goes on "
     "without the edit.",
     COMPLETE({"^", COMP_NONE, "continue"})},
    {"reset", NULL, 0, 0, cmd_reset, "reset", "restart from the case's initial state",
     "Rebuilds the run from the current vehicle and case at t = 0, applying any edits; "
     "the next `run` or `step` stores a new run.",
     NULL},
    {"input", NULL, 1, -1, cmd_input,
     "input NAME step T VALUE | ramp T0 T1 VALUE | doublet T0 WIDTH AMPLITUDE | 3211 T0 WIDTH "
     "AMPLITUDE | sine AMPLITUDE FREQUENCY [T0] | table FILE | off | input gust table FILE | input list",
     "schedule a control input or a flapping parameter in time",
     "NAME is de, da, dr (deg), thrust (N), flap.f (Hz), flap.h0 (m), flap.theta0, flap.thetaM, "
     "flap.phase (deg). The schedule's value is added to the set value (`set de 2`, `set thrust 10`, "
     "`set flap.f 5`): `step` from T on; `ramp` from 0 at T0 to VALUE at T1, then held; `doublet` "
     "+AMPLITUDE for WIDTH s from T0, then -AMPLITUDE for WIDTH s; `3211` the flight-test input, "
     "+ - + - for 3, 2, 1 and 1 WIDTHs; `sine` AMPLITUDE sin(2 pi FREQUENCY (t - T0)) from T0 "
     "(FREQUENCY in Hz); `table` two columns of FILE (t in s, value; blanks or commas; # "
     "comments), linear between its points, its end values held, at most 128 points in 2047 bytes of text: the numbers are "
     "kept, not the file's name. A number may carry a unit (`0.5s`, `0.01rad`). The schedule is the "
     "case parameter input.NAME (its text, `show input.*`), so it is saved with the case and stored "
     "with every run, and `rerun` flies it again bit for bit. `input gust table FILE` reads the wind "
     "against distance flown (m, m/s) into gust.table and sets gust.model table. `input list` shows "
     "the set values and the schedules. A control the aero model lacks is refused when the run is "
     "built: option 2 has the elevator (the tail) only; flapping parameters need aero uvlm. The "
     "applied values are the variables de, da, dr, thrust, flap_f, flap_h0, flap_theta0, "
     "flap_thetaM, flap_phase.",
     COMPLETE({"^", COMP_NONE, "de da dr thrust flap.f flap.h0 flap.theta0 flap.thetaM flap.phase gust list"},
              {"^gust", COMP_NONE, "table"}, {"table", COMP_FILE, NULL},
              {"^*", COMP_NONE, "step ramp doublet 3211 sine table off"})},
    {"print", NULL, 1, -1, cmd_print, "print VAR...",
     "print current values of variables, tab-separated, full precision",
     "One line of values (17 significant digits) in the order given, for scripts and awk; "
     "blanks or commas separate the names (print t,x z). "
     "`help variables` lists the names with their frames and units.",
     COMPLETE({"", COMP_VAR, NULL})},
    {"watch", NULL, 1, -1, cmd_watch, "watch VAR... [every N] | watch off",
     "print variables live while run and step advance",
     "A header line starting with # names the variables and units; then one tab-separated "
     "line every N steps (default 1) and after the last step. Names as for `print`.",
     COMPLETE({"^", COMP_VAR, "off"}, {"every", COMP_NONE, NULL}, {"", COMP_VAR, "every"})},
    {"modes", NULL, 0, 2, cmd_modes, "modes [long|lat|full|trim] | modes long|lat matrices",
     "eigenvalues of the linear model and the named modes",
     "Longitudinal (eq. 3.5) and lateral (eq. 3.6) state matrices about the reference "
     "condition, or `full`: the numerical Jacobian of the nonlinear model of the case's "
     "aero model (none or linear: a model with a wake has no state-only Jacobian). One line per mode: name, real and imaginary part, damping ratio, natural "
     "frequency, period, time to half (or double) amplitude. Modes are named by the states "
     "that dominate their eigenvectors (phugoid, short-period, dutch-roll, roll-subsidence, "
     "spiral; else unnamed(STATES)). long and lat always use the option-1 derivatives (a note "
     "says so under another aero model) and ignore CDconst. `trim`: the modes of the trimmed "
     "flight of the case's own model (the Jacobian about the trim for aero linear; for aero "
     "uvlm identified from 2-s perturbation runs, with the fit residual; for a flapping wing's "
     "periodic trim the Floquet modes: the multipliers mu of the monodromy matrix, from 9 "
     "perturbed periods after a warm-up cycle, and the exponents ln(mu)/T, named after the "
     "modes of the wing held still whose eigenvectors they match; multipliers below 1e-3 are "
     "unresolved-N). `modes long matrices` and "
     "`modes lat matrices` print A and B of x' = A x + B u, a row per state: the inputs de, thrust "
     "and the wind ug, wg (long), da, dr, vg (lat), SI units and rad, FM axes.",
     COMPLETE({"^", COMP_NONE, "long lat full trim"}, {"^long", COMP_NONE, "matrices"},
              {"^lat", COMP_NONE, "matrices"})},
    {"trim", NULL, 0, 3, cmd_trim, "trim [vT SPEED [UNIT] | gamma ANGLE [UNIT]]",
     "find the steady (or periodic) flight of the current vehicle and case and start from it",
     "`trim` finds the steady, wings-level, unaccelerated flight with the controls as set: "
     "vT, alpha and gamma free (an unpowered vehicle glides); `trim vT SPEED` fixes the "
     "airspeed and frees the elevator instead (tail.incidence for aero uvlm, de for aero "
     "linear when the vehicle has a Cmde); `trim gamma ANGLE` fixes the flight-path angle "
     "(climb positive) and frees vT, alpha and a constant thrust along the body axis (the "
     "input thrust, N). Neither is offered for a flapping wing yet. Any aero model but none; aero uvlm with the "
     "prerolled wake of steady flight at the case's dt and wake settings. A flapping wing "
     "(flap.h0 or flap.theta0 non-zero, flap.f > 0) gets its periodic flight: the body state "
     "(uB, wB, q, theta) at the start of a cycle that the first two periods give back on "
     "average (the first flies the prerolled wake, the second the periodic one), by Newton "
     "shooting on the one-period map (position free). Prints vT, alpha, gamma, theta, the "
     "freed control (a periodic trim also q and the cycle means) and the residual of each "
     "equation, writes the case's init.* (and the control), and resets: `run` starts from "
     "the trim. When there is none it says which equation could not be satisfied, the "
     "closest point and which unknown hit its bound, and changes nothing.",
     COMPLETE({"^", COMP_NONE, "vT gamma"})},
    {"excite", NULL, 1, 3, cmd_excite, "excite MODE [AMPLITUDE] | excite trim MODE [AMPLITUDE]",
     "start from the reference condition (or the trim) perturbed along a mode",
     "Sets the case's initial state to the reference condition plus the mode's eigenvector "
     "scaled so that the largest of du/u0, w/u0, v/u0 and the angles (rad) equals "
     "AMPLITUDE (default 0.01), then resets; x and y go to 0, init.z (the altitude) stays. "
     "MODE is a name printed by `modes` (the option-1 derivatives). `excite trim MODE` trims "
     "(as `trim`: init.* and any freed control written) and starts on a mode printed by "
     "`modes trim` instead: the trimmed state plus that mode's eigenvector, scaled the same "
     "way by vT (for a flapping wing a Floquet mode, at the cycle start).",
     COMPLETE({"^", COMP_MODE, NULL})},
    {"compare", NULL, 1, 16, cmd_compare, "compare linear [long|lat] [to FILE] | compare ID ID... [all | METRIC...] | compare sweep ID",
     "the run against the linear solution, or stored runs side by side",
     "`compare linear` propagates the linear model from the run's initial perturbation and "
     "prints, per variable, the largest |nonlinear - linear| over the recorded run, "
     "normalized by u0 for velocities (the seed's epsilon_u, epsilon_v) and by the largest "
     "linear value for rates and angles; `to FILE` also plots these errors over time "
     "(the seed's figures 3.7 and 3.9). `compare ID ID...` prints the parameters, then the "
     "metrics, that differ between stored runs (bit for bit; NULL, shown as -, where a run "
     "has none), one column per run and a difference column in the row's unit: for two "
     "runs the second minus the first, for more the largest minus the smallest (- when a "
     "value is text or NULL); a last line counts the rows equal in every run that were "
     "left out, which `all` after the ids lists too; with METRIC names after the ids (period_uB "
     "final_gamma ...) only those metrics, in that order, equal or not (the thesis-tables script "
     "prints its tables so); `compare sweep ID` those of a sweep's runs. An ID is a run id, `last` "
     "(the newest stored run) or `last-N` (the N-th before it), as everywhere a run id is taken.",
     COMPLETE({"to", COMP_FILE, NULL}, {"^", COMP_RUN_ID, "linear"}, {"^linear", COMP_NONE, "long lat to"},
              {"^linear *", COMP_NONE, "to"}, {"^sweep", COMP_NONE, NULL}, {"", COMP_RUN_ID, "all"})},
    {"runs", NULL, 0, 4, cmd_runs, "runs [case NAME] [last N]", "list the stored runs",
     "A table of the runs in the database, oldest first: id, case, vehicle, stepper, aero "
     "model, time step, end time, steps, status, wall time, start time.",
     COMPLETE({"case", COMP_CASE, NULL}, {"last", COMP_NONE, NULL}, {"", COMP_NONE, "case last"})},
    {"metrics", NULL, 0, -1, cmd_metrics, "metrics [ID] [VAR...]",
     "a run's metrics: stationary values, amplitudes, period, damping, settling time",
     "Prints the metrics of stored run ID (without one, the current run: from the database "
     "if it is stored, else from its samples in memory), one row per variable: final, and "
     "over the last whole cycle (the last flapping period when the wing flaps, else the last "
     "period of the run's longest oscillation, else the last tenth of the run) mean, min, "
     "max, amp (half the peak-to-peak) and rms (of the deviation from the mean); where the "
     "variable oscillates period [s], freq [Hz] and zeta (the damping ratio, from the decay "
     "of successive peaks), and settle [s], the time after which it stays within metrics.tol "
     "(default 0.1 %) of its stationary value. With a flapping wing period, freq, zeta and "
     "settle are those of the cycle mean (the flight under the flapping). `-` marks what "
     "cannot be measured (NULL in the database); with VAR names only those variables are "
     "printed, then the reason for each of their metrics not measured. "
     "Every run gets them at the end of each `run` or `step`, from the samples it keeps "
     "(store.dt, store.every): a period must span at least 8 samples to be measured. "
     "In the database they are the rows of the table metrics named KIND_VAR (period_uB), "
     "which `compare` and `plot runs` use.",
     COMPLETE({"^", COMP_RUN_ID, NULL}, {"", COMP_VAR, NULL})},
    {"rerun", NULL, 1, 2, cmd_rerun_runs, "rerun ID | rerun sweep ID", "run a stored run again from its snapshot",
     "Rebuilds the vehicle, case and settings the run started from and runs as many steps "
     "again; with store.runs on the result is stored as a new run, bit-identical to the "
     "old one; a run that stopped (`run until`) stops again on its stored condition, with "
     "its steps as the max, and one that reached the ground stops there again: the same "
     "status and step. The session's own vehicles and cases are not touched. A run stored without "
     "a single step (its process was killed before) cannot be run again: an error says so. "
     "`rerun sweep ID` runs every run of a sweep again, in point order.",
     COMPLETE({"^sweep", COMP_NONE, NULL}, {"^", COMP_RUN_ID, "sweep"})},
    {"sweep", NULL, 1, -1, cmd_sweep,
     "sweep PARAM LIST [PARAM LIST ...] [jobs N] [trim] [run TIME] [name NAME] [slurm DIR [submit]] | "
     "sweep resume ID [jobs N] | sweep show ID [METRIC...] | sweep status ID",
     "run the current vehicle and case for every combination of parameter values",
     "Every combination of the lists (a cartesian product, the first parameter varying slowest) "
     "is one point: the current vehicle and case with those values set, run from the case's "
     "initial state (with `trim`: from its own trim, the glide `trim` finds, a failed trim "
     "making the point an error with trim's reason) for TIME (default tend) and stored as a run of the current database, with "
     "the sweep and the point's values (tables sweeps, sweep_points, sweep_values). LIST is "
     "v1,v2,... (a unit after the list applies to each value: `sweep init.uI 30,40 kt`), A:B:N "
     "(N values from A to B inclusive) or A:B:N log; choices too (`sweep stepper ab2,rk4`). "
     "Any vehicle, case or session parameter but threads can be swept. "
     "The points run in N worker processes (default: one per core), each with cores / N "
     "vortex-lattice threads; a progress line on a terminal says how far it is. A point that "
     "fails (its values are refused, it diverges) is stored with its error and the others go "
     "on; a worker that dies is reported and its point marked killed; a point whose run "
     "reached the ground (stop.ground) has its run's status, ground. Ctrl-C stops the "
     "workers, keeps the finished points and marks the sweep interrupted; `sweep resume ID` "
     "runs the points that are missing (not run, interrupted, killed). `sweep show ID "
     "[METRIC...]` prints one line per point: its values, status, run and the metrics named "
     "(final_gamma, final_vT, ...). `plot runs M vs PARAM sweep ID` plots a sweep, `compare "
     "sweep ID` and `rerun sweep ID` take its runs. `slurm DIR` writes a Slurm job array for the "
     "sweep into DIR instead (see SWEEPS AND CLUSTERS in dymoflaps(1)); `submit` also calls "
     "sbatch, and `sweep status ID` asks Slurm how far it is.",
     COMPLETE({"^", COMP_PARAM, "resume show status"})},
    {"sweeps", NULL, 0, 0, cmd_sweeps, "sweeps", "list the stored sweeps",
     "A table of the sweeps in the database, oldest first: id, name, points, how many are "
     "complete (with those whose runs stopped: ground, stopped), failed and missing, status, "
     "vehicle, case, start time and the command. A point's status is its run's.",
     COMPLETE({"^", COMP_NONE, NULL})},
    {"save", save_subs, 1, 2, cmd_save, "save vehicle|case [NAME]",
     "save the current vehicle or case in the database",
     "Saves under its own name or NAME, replacing a saved one of that name.",
     COMPLETE({"^", COMP_SUB, NULL})},
    {"load", load_subs, 2, 2, cmd_load, "load vehicle|case NAME | load run ID",
     "load a saved vehicle or case, or make a stored run current",
     "`load vehicle NAME` and `load case NAME` (`vehicle list saved`, `case list saved` "
     "list them) add the saved object to the session (or "
     "replace the one of that name) and make it current. `load run ID` makes the stored "
     "run's final state current, so `print`, `watch`, `show` and `run` work on it; "
     "continuing it is not stored, since it does not start from a case's initial state.",
     COMPLETE({"^", COMP_SUB, NULL}, {"^vehicle", COMP_SAVED_VEHICLE, NULL},
              {"^case", COMP_SAVED_CASE, NULL}, {"^run", COMP_RUN_ID, NULL})},
    {"db", db_subs, 1, -1, cmd_db,
     "db open FILE | close | info | schema | delete run ID | export ID FILE.csv | vacuum | merge FILE...",
     "the SQLite database",
     "The database is ./dymoflaps.db unless --db FILE or DYMOFLAPS_DB says otherwise "
     "(:memory: for a throw-away one); it is opened when first needed. `db info` prints "
     "the file, schema version, counts, the file's size and its largest runs; `db schema` "
     "the embedded schema; `db export` writes a run's samples as CSV with a header row of "
     "names and units; `db delete run ID` deletes a run and gives its pages back to the "
     "file at once (a file made before version 3 after one `db vacuum`). Both say on "
     "stderr what they did. `db merge FILE...` copies the runs (with their samples, state, "
     "parameters and metrics), saved vehicles and cases, and sweeps of other database files "
     "into this one in one transaction (all or nothing): ids are renumbered, a run or sweep "
     "already here (the same uuid) is not copied again but a sweep's missing points are "
     "filled in from the files, a saved vehicle or case of a name already here is kept; an "
     "older file is migrated first, a newer, corrupt or missing one refuses the merge. "
     "Merging the same files again changes nothing.",
     COMPLETE({"^", COMP_SUB, NULL}, {"^open", COMP_FILE, NULL}, {"^delete", COMP_NONE, "run"},
              {"^delete run", COMP_RUN_ID, NULL}, {"^export", COMP_RUN_ID, NULL}, {"^export *", COMP_FILE, NULL},
              {"^merge", COMP_FILE, NULL})},
    {"plot", NULL, 1, -1, cmd_plot,
     "plot Y[,Y...] [vs X] [run ID...|last N] [to FILE] [script FILE.gp] | plot traj ... | "
     "plot runs M[,M...] vs PARAM run ID...|last N|sweep ID [to FILE] | plot live Y[,Y...] [every N] | "
     "plot live off",
     "plot variables with gnuplot: in a window, in the terminal, or to a file",
     "Y and X are names of the variable list (X defaults to t); a Y may also be an "
     "expression of variables, numbers and gnuplot's functions, e.g. 'z + 9.81/2*t**2'. "
     "Without `run` the current run's recorded samples are plotted; with `run ID` "
     "(repeatable) or `last N` stored runs overlay, each named in the legend. `plot runs` "
     "plots metrics (KIND_VAR of `help metrics`: final_z, period_uB, ..., or expressions of them) of stored runs against one of "
     "their parameters, one point per run: convergence studies on log axes; with `sweep ID` the "
     "complete runs of a sweep, one curve per value of the other swept parameters. `to FILE` picks the terminal from the extension (.png, "
     ".svg, .pdf, .txt); otherwise plot.term decides (auto: a window when there is a "
     "display and gnuplot has a window terminal, else text sized to the terminal). "
     "gnuplot has DYMOFLAPS_PLOT_TIMEOUT seconds (60) to read and draw a plot. `script FILE.gp` writes a standalone "
     "gnuplot script with its data instead. `plot traj` draws the trajectory in the "
     "inertial x-z plane with equal axes. `plot live` redraws while `run` advances, at "
     "most every 0.5 s and never more than about 5 % of the run. Axis labels carry units; "
     "plot.logx and plot.logy make log axes.",
     COMPLETE({"to", COMP_FILE, NULL}, {"script", COMP_FILE, NULL}, {"run", COMP_RUN_ID, NULL},
              {"last", COMP_NONE, NULL}, {"every", COMP_NONE, NULL}, {"^runs", COMP_METRIC, NULL},
              {"^runs *", COMP_NONE, "vs"}, {"^runs * vs", COMP_PARAM, NULL}, {"vs", COMP_VAR, NULL},
              {"^", COMP_VAR, "runs traj live"}, {"", COMP_VAR, NULL})},
    {"replot", NULL, 0, 0, cmd_replot, "replot", "repeat the last plot with fresh data",
     "Re-reads the data (the current run may have advanced) and draws the last plot again.",
     NULL},
    {"source", NULL, 1, 1, cmd_source, "source FILE", "run the commands of a script",
     "Lines run in order; the first error stops the script and names FILE:LINE. A relative "
     "FILE not found in the working directory is looked for beside the script that sources "
     "it, then by its name in the installed data directory (PREFIX/share/dymoflaps) and in "
     "the data/ directory of the tree the program was built in: `source jetstar.dmf` works "
     "from any directory. The error names the directories searched.",
     COMPLETE({"^", COMP_FILE, NULL})},
    {"echo", NULL, 0, -1, cmd_echo, "echo [TEXT...]", "print text", "Prints its arguments.",
     NULL},
    {"help", NULL, 0, 1, cmd_help, "help [COMMAND|parameters|variables|steppers|aero|frames]",
     "list commands, or explain one", "Without an argument, lists the commands.",
     COMPLETE({"^", COMP_COMMAND, "parameters variables steppers aero frames"})},
    {"quit", NULL, 0, 0, cmd_quit, "quit", "leave dymoflaps", "Also `exit` and end of input.",
     NULL},
    {"exit", NULL, 0, 0, cmd_quit, "exit", "leave dymoflaps", "Same as `quit`.",
     NULL},
};
const int dmf_ncommands = (int)(sizeof dmf_commands / sizeof dmf_commands[0]);
