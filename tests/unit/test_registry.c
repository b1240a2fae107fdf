/* test_registry.c - the tables built from the models' own descriptors:
 * names unique, choice defaults valid, every model's parameters inside its
 * configuration slot, outputs counted as the registry rows say, registry
 * names equal to the models' own. */
#include "testutil.h"
#include "dmf/vars.h"

static void test_parameter_names_unique(void **state)
{
    (void)state;
    int n = dmf_param_count();
    assert_true(n > 100);
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            if (strcmp(dmf_param_at(i)->name, dmf_param_at(j)->name) == 0)
                fail_msg("parameter %s is listed twice", dmf_param_at(i)->name);
    assert_null(dmf_param_at(n));
    assert_null(dmf_param_at(-1));
}

/* Grouped by scope, as `show all` prints them. */
static void test_parameters_grouped_by_scope(void **state)
{
    (void)state;
    for (int i = 1; i < dmf_param_count(); i++)
        assert_true(dmf_param_at(i - 1)->scope <= dmf_param_at(i)->scope);
}

static dmf_param_target defaults(dmf_vehicle *v, dmf_case *c, dmf_settings *s)
{
    dmf_vehicle_defaults(v, "v");
    dmf_case_defaults(c, "c");
    dmf_settings_defaults(s);
    dmf_param_target t = {v, c, s};
    return t;
}

static void test_choice_defaults_are_choices(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
    dmf_param_target t = defaults(&v, &c, &s);
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (p->type != DMF_P_CHOICE) continue;
        int k = (int)dmf_param_get(p, t), n = 0;
        while (p->choices[n]) n++;
        if (!(k >= 0 && k < n)) fail_msg("%s: default '%s' is not one of its choices", p->name, p->def_text);
        assert_string_equal(p->choices[k], p->def_text);
    }
}

/* A model's rows lie inside its slot of the vehicle or the case. */
static void check_rows(const char *model, const dmf_param *rows, int n)
{
    for (int i = 0; i < n; i++) {
        size_t size = rows[i].type == DMF_P_TEXT ? DMF_TEXT_MAX
                      : rows[i].type == DMF_P_CHOICE ? sizeof(int)
                      : rows[i].type == DMF_P_INT ? sizeof(long) : sizeof(double);
        if (rows[i].offset + size > DMF_MODEL_CFG_BYTES)
            fail_msg("%s: parameter %s lies outside its configuration slot", model, rows[i].name);
        if (rows[i].scope == DMF_SCOPE_SETTINGS)
            fail_msg("%s: parameter %s: models have vehicle or case parameters", model, rows[i].name);
        assert_non_null(dmf_param_find(rows[i].name));
    }
}

static void test_model_rows_in_their_slots(void **state)
{
    (void)state;
    for (int k = 0; dmf_aero_models[k]; k++)
        check_rows(dmf_aero_models[k]->name, dmf_aero_models[k]->params, dmf_aero_models[k]->nparams);
    for (int k = 0; dmf_steppers[k]; k++)
        check_rows(dmf_steppers[k]->name, dmf_steppers[k]->params, dmf_steppers[k]->nparams);
}

/* A parameter set through the table lands in its model's slot. */
static void test_model_parameter_reaches_its_slot(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
    dmf_param_target t = defaults(&v, &c, &s);
    char err[256];
    assert_int_equal(dmf_param_set(dmf_param_find("u0"), t, "42", err, sizeof err), 0);
    assert_true(dmf_vehicle_linear(&v)->u0 == 42);
    assert_int_equal(dmf_param_set(dmf_param_find("wing.nx"), t, "7", err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("flap.f"), t, "3 Hz", err, sizeof err), 0);
    dmf_vehicle v0;
    dmf_vehicle_defaults(&v0, "v");
    /* wing.nx changed the uvlm slot and nothing of the linear one but u0 */
    assert_memory_not_equal(v.aero[DMF_AERO_ID_uvlm].bytes, v0.aero[DMF_AERO_ID_uvlm].bytes,
                            DMF_MODEL_CFG_BYTES);
    assert_memory_equal(v.aero[DMF_AERO_ID_constant].bytes, v0.aero[DMF_AERO_ID_constant].bytes,
                        DMF_MODEL_CFG_BYTES);
    assert_true(dmf_param_get(dmf_param_find("flap.f"), t) == 3);
}

static void test_variables(void **state)
{
    (void)state;
    int outputs = 0;
    for (int k = 0; dmf_aero_models[k]; k++) outputs += dmf_aero_models[k]->noutputs;
    assert_int_equal(DMF_NVARS, DMF_NCORE_VARS + outputs);
    for (int i = 0; i < DMF_NVARS; i++)
        assert_int_equal(dmf_var_find(dmf_var_at(i)->name), i); /* unique */
    assert_null(dmf_var_at(DMF_NVARS));
    assert_int_equal(dmf_var_find("Fconst"), DMF_NVARS - 1); /* the last model's, last */
    assert_int_equal(dmf_var_find("CLw"), DMF_NCORE_VARS);
}

static void test_registry_names(void **state)
{
    (void)state;
    int k = 0;
    for (; dmf_aero_models[k]; k++) {
        assert_string_equal(dmf_aero_models[k]->name, dmf_aero_names[k]);
        assert_ptr_equal(dmf_aero_find(dmf_aero_names[k]), dmf_aero_models[k]);
    }
    assert_int_equal(k, DMF_NAERO);
    for (k = 0; dmf_steppers[k]; k++) {
        assert_string_equal(dmf_steppers[k]->name, dmf_stepper_names[k]);
        assert_ptr_equal(dmf_stepper_find(dmf_stepper_names[k]), dmf_steppers[k]);
    }
    assert_int_equal(k, DMF_NSTEPPERS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parameter_names_unique),
        cmocka_unit_test(test_parameters_grouped_by_scope),
        cmocka_unit_test(test_choice_defaults_are_choices),
        cmocka_unit_test(test_model_rows_in_their_slots),
        cmocka_unit_test(test_model_parameter_reaches_its_slot),
        cmocka_unit_test(test_variables),
        cmocka_unit_test(test_registry_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
