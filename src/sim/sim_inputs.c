/* sim_inputs.c - a run's inputs: the case's schedules and gust field,
 * checked against the aero model when the run is built and evaluated into
 * sim->inputs at every time the model is asked for loads. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "dmf/param.h"
#include "dmf/sim.h"

static const char *const flap_params[DMF_NFLAP] = {"flap.f", "flap.h0", "flap.theta0", "flap.thetaM",
                                                   "flap.phase"};

/* Is control i (de, da, dr) set or scheduled in this case? */
static int control_used(const dmf_sim *sim, int i)
{
    const double set[3] = {sim->cas.de, sim->cas.da, sim->cas.dr};
    return set[i] != 0 || sim->schedule[i].kind != DMF_SCHED_OFF;
}

int dmf_sim_inputs_init(dmf_sim *sim, char *err, size_t errlen)
{
    const dmf_aero_type *aero = sim->aero_type;
    for (int i = 0; i < DMF_NINPUTS; i++) {
        char why[256];
        if (dmf_schedule_parse(-1, sim->cas.input[i], &sim->schedule[i], why, sizeof why) != 0) {
            snprintf(err, errlen, "input.%s: %s", dmf_input_at(i)->name, why);
            return -1;
        }
    }
    static const unsigned bit[3] = {DMF_CTRL_DE, DMF_CTRL_DA, DMF_CTRL_DR};
    for (int i = 0; i < 3; i++)
        if (control_used(sim, i) && !(aero->controls & bit[i])) {
            snprintf(err, errlen, "%s is set or scheduled, but aero %s has no such control surface%s%s",
                     dmf_input_at(i)->name, aero->name, aero->controls_why ? ": " : "",
                     aero->controls_why ? aero->controls_why : "");
            return -1;
        }
    dmf_param_target t = {&sim->vehicle, &sim->cas, NULL};
    for (int k = 0; k < DMF_NFLAP; k++) {
        sim->flap_set[k] = dmf_param_get_si(dmf_param_find(flap_params[k]), t);
        if (sim->schedule[DMF_IN_FIRST_FLAP + k].kind != DMF_SCHED_OFF && !aero->motion_period) {
            snprintf(err, errlen, "input.%s is scheduled, but aero %s has no flapping wing (aero uvlm has)",
                     flap_params[k], aero->name);
            return -1;
        }
    }
    if (dmf_wind_init(&sim->wind, &sim->cas, err, errlen) != 0) return -1;
    if (sim->wind.model != DMF_GUST_NONE) {
        sim->inputs.wind.at = dmf_wind_at_point;
        sim->inputs.wind.ctx = &sim->wind;
    }
    return 0;
}

void dmf_sim_inputs_free(dmf_sim *sim) { dmf_wind_free(&sim->wind); }

/* The applied value of input i at t: the set value plus the schedule. */
static double applied(const dmf_sim *sim, int i, double t)
{
    double set = i == DMF_IN_de ? sim->cas.de : i == DMF_IN_da ? sim->cas.da : i == DMF_IN_dr ? sim->cas.dr
                 : i == DMF_IN_thrust ? sim->cas.thrust : sim->flap_set[i - DMF_IN_FIRST_FLAP];
    return set + dmf_schedule_value(&sim->schedule[i], t) * dmf_input_to_si(i);
}

void dmf_sim_inputs_at(dmf_sim *sim, double t) { dmf_sim_controls_at(sim, t, &sim->inputs.controls); }

int dmf_sim_has_inputs(const dmf_sim *sim)
{
    int any = sim->cas.de != 0 || sim->cas.da != 0 || sim->cas.dr != 0 || sim->cas.thrust != 0 ||
              sim->wind.model != DMF_GUST_NONE;
    for (int i = 0; i < DMF_NINPUTS; i++) any |= sim->schedule[i].kind != DMF_SCHED_OFF;
    return any;
}

void dmf_sim_controls_at(const dmf_sim *sim, double t, dmf_controls *c)
{
    c->de = applied(sim, DMF_IN_de, t);
    c->da = applied(sim, DMF_IN_da, t);
    c->dr = applied(sim, DMF_IN_dr, t);
    c->thrust = applied(sim, DMF_IN_thrust, t);
    c->flap_given = 0;
    for (int k = 0; k < DMF_NFLAP; k++) c->flap_given |= sim->schedule[DMF_IN_FIRST_FLAP + k].kind != DMF_SCHED_OFF;
    c->flap_f = applied(sim, DMF_IN_flap_f, t);
    c->flap_h0 = applied(sim, DMF_IN_flap_h0, t);
    c->flap_theta0 = applied(sim, DMF_IN_flap_theta0, t);
    c->flap_thetaM = applied(sim, DMF_IN_flap_thetaM, t);
    c->flap_phase = applied(sim, DMF_IN_flap_phase, t);
}

/* The Dryden record must reach as far as the flight may go in nsteps:
 * twice the present speed and 10 m/s more, and ten scale lengths. */
int dmf_sim_inputs_reserve(dmf_sim *sim, long nsteps)
{
    if (sim->wind.model != DMF_GUST_DRYDEN) return 0;
    double speed = v3_norm(dmf_state_vel(sim->now.U));
    double reach = (2 * speed + 10) * (double)nsteps * sim->cas.dt + 10 * sim->wind.L;
    double xi = dmf_wind_xi(&sim->wind, dmf_state_pos(sim->now.U));
    return dmf_wind_reserve(&sim->wind, xi + reach, sim->err, sizeof sim->err);
}
