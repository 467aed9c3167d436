/*
 * The simulator: the integrator (integrator.h: ARKODE's explicit 8th-order
 * pair, CVODE's BDF where a segment is stiff) over the model, with samplers,
 * events and restarts.
 *
 * Time model. cvt_sim_time() is the time up to which the run is complete:
 * every sample strictly before it has been delivered, and commands (set,
 * ratio) apply exactly at it. Samples are taken from the solver's dense
 * output at exact multiples of each sampler's interval, so the interval never
 * changes the trajectory. A sample at exactly a command's time shows the
 * values after the command.
 *
 * The integrator stops exactly at every discontinuity: the model's hard
 * stops (ratio kinks) and requested stops (stop times), the model's events
 * (root finding: the efficiency switch at T_s = 0, the engine idle
 * governor, bump edges, ...), and restarts there. The simulator knows no
 * component; the model (model.h) answers its questions.
 *
 * Ownership: the sim owns its integrator (and with it the SUNDIALS memory)
 * and a copy of the parameters; sampler contexts belong to the caller and
 * must outlive the sim.
 * Failure: every function returning int returns 0 or -1 with err filled.
 * After a solver failure the sim stays at the time of failure.
 */
#ifndef CVTBENCH_SIM_H
#define CVTBENCH_SIM_H

#include "cvtbench/core/model.h"
#include "cvtbench/core/error.h"

struct cvt_sim;

typedef void (*cvt_sample_fn)(void *ctx, const struct cvt_point *pt);

#define CVT_SIM_MAX_SAMPLERS 8

/* Validates p and sets up the study's model at its initial state, t = 0. */
int cvt_sim_create(struct cvt_sim **out, const struct cvt_params *p,
		   struct cvt_error *err);
/* The same with extra components after the study's (cvt_model_init_with);
 * the components must outlive the sim. */
int cvt_sim_create_with(struct cvt_sim **out, const struct cvt_params *p,
			const struct cvt_component *const *extra, int nextra,
			struct cvt_error *err);
void cvt_sim_free(struct cvt_sim *sim);

/* Sampler flags. */
#define CVT_SAMPLE_GEOMETRY 1u /* fill geom, rp_dot, rs_dot, vax_* (a root solve) */
#define CVT_SAMPLE_LIGHT    2u /* without the ledger (NAN): interpolates the motion
				* states only, for 1 ms grids (summary, metrics) */
#define CVT_SAMPLE_MOTION   4u /* as LIGHT, and only the fields of
				* cvt_model_motion_point (speeds, modes) */
#define CVT_SAMPLE_CUBIC    8u /* as LIGHT, the states from the cubic through
				* the step's end values and rates: no
				* evaluation at all (a measured log's times) */

/*
 * Delivers a sample at every t = k * every (k = 0, 1, ...) from now on.
 * flags: CVT_SAMPLE_* (0: every field but geometry). Fails on a bad
 * interval or too many samplers.
 */
int cvt_sim_add_sampler(struct cvt_sim *sim, double every, unsigned flags,
			cvt_sample_fn fn, void *ctx, struct cvt_error *err);

/*
 * A sampler at the given times instead of a grid (n of them, not
 * decreasing, owned by the caller and outliving the run; those before now
 * are skipped): a measured log's own times, read from the dense output as
 * a grid sampler's points are.
 */
int cvt_sim_add_times(struct cvt_sim *sim, const double *times, size_t n, unsigned flags,
		      cvt_sample_fn fn, void *ctx, struct cvt_error *err);

/*
 * Gates the sampler added last: at each step, before its grid points in
 * that step are delivered, gate(ctx, end) is asked once with the motion
 * point (cvt_model_motion_point) at the step's end, a copy of the state
 * that costs no reading; 0 skips them, never to be delivered. The gate sees
 * every step's end in order (an end twice where a restart follows it), so
 * it may also reduce over the steps.
 */
typedef int (*cvt_gate_fn)(void *ctx, const struct cvt_point *end);
int cvt_sim_gate_sampler(struct cvt_sim *sim, cvt_gate_fn gate, struct cvt_error *err);

/*
 * The largest value of get(point) on the grid t = k * every from now on,
 * exactly as a sampler on that grid (flags CVT_SAMPLE_LIGHT) would find it
 * (the first grid time where it is reached, its value bit for bit), but
 * without evaluating every grid point: each step's grid points are screened
 * with a cheap bound (a cubic through the step's end values and rates, its
 * error measured at the step's midpoint) and only the points that could
 * hold the step's largest value above the peak so far are evaluated
 * exactly (the one with the largest bound first). get must be a smooth function of
 * the point within a segment (a channel's value). *out is reset here and
 * must outlive the run; out->value is -INFINITY until the first sample.
 */
struct cvt_peak {
	double value, t;
	long exact;      /* grid points evaluated exactly */
	long screened;   /* grid points the bound ruled out */
};
typedef double (*cvt_peak_fn)(const struct cvt_point *pt);
int cvt_sim_add_peak(struct cvt_sim *sim, double every, cvt_peak_fn get, struct cvt_peak *out,
		     struct cvt_error *err);
/*
 * The largest value of get(point) the run reaches, not on a grid: each
 * step's largest value of the cubic through its ends' values and rates
 * (exact at the step ends; between them within the cubic's error, (w h)^4
 * / 384 of a mode's amplitude), out->t the step's end. Costs no reading:
 * for a quantity that rises step after step, where a grid tracker must read
 * a point in every step.
 */
int cvt_sim_add_reach(struct cvt_sim *sim, cvt_peak_fn get, struct cvt_peak *out,
		      struct cvt_error *err);

double cvt_sim_time(const struct cvt_sim *sim);
const struct cvt_params *cvt_sim_params(const struct cvt_sim *sim);
const struct cvt_model *cvt_sim_model(const struct cvt_sim *sim);

/*
 * The rows the extra components (cvt_sim_create_with) bring: their
 * parameters (own ones made absolute; cvt_sim_create_with starts them at
 * their defaults) and their channels (outputs made absolute; read them
 * with cvt_channel_value). The global tables do not have them.
 */
const struct cvt_param_info *cvt_sim_extra_params(const struct cvt_sim *sim, size_t *n);
/* A parameter by name: the table's, else an extra component's (NULL: none). */
const struct cvt_param_info *cvt_sim_param_find(const struct cvt_sim *sim, const char *name);
/* The channels of this run, in order: cvt_channels_for's, then the extra
 * components' that apply; returns how many went into out (at most max). */
struct cvt_channel_info;
size_t cvt_sim_channels(const struct cvt_sim *sim, const struct cvt_channel_info **out, size_t max);

/*
 * Integrates to time t (>= cvt_sim_time) delivering every sample before t.
 * No stop ever shortens a step: the integrator steps past t either way, so
 * the step sequence is the same as if t had not been asked for. With
 * stop_exactly the state at t is then that of a step ending exactly at t
 * (use it when a command follows: a frame-by-frame run, a replay and a
 * headless run reach the same state bit for bit); without, the run is
 * complete up to t and the integrator stays ahead (the live TUI's frames).
 */
int cvt_sim_advance(struct cvt_sim *sim, double t, int stop_exactly,
		    struct cvt_error *err);

/*
 * The player's next command time (INFINITY: none). Since stops no longer
 * shorten steps (cvt_sim_advance) it changes nothing; kept so that players
 * need not change.
 */
void cvt_sim_set_next_stop(struct cvt_sim *sim, double t);

/* Delivers the samples at exactly the current time (the end of a run). */
void cvt_sim_flush(struct cvt_sim *sim);

/* Sets a parameter (user units) at the current time; validated, restarts. */
int cvt_sim_set(struct cvt_sim *sim, const struct cvt_param_info *pi,
		double value, struct cvt_error *err);

/*
 * Installs parameters next (the engine curve, several at once) at the
 * current time; validated, restarts. what names the change in messages.
 * Parameters whose row is not live (struct cvt_param_info.structural) may
 * change only before anything has run; one that decides the model's parts
 * then rebuilds the model, with the extra components it was created with.
 */
int cvt_sim_set_params(struct cvt_sim *sim, const struct cvt_params *next, const char *what,
		       struct cvt_error *err);

/* Ratio command (model.h) at the current time, by the ratio law; value only
 * for CVT_RATIO. A refused command leaves the run unchanged. */
/* Whether cvt_sim_ratio would take the command (0) or refuse it (-1, err);
 * the run is left as it was. */
int cvt_sim_ratio_check(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
			struct cvt_error *err);
int cvt_sim_ratio(struct cvt_sim *sim, enum cvt_ratio_command cmd, double value,
		  struct cvt_error *err);
/* The ratio the law is heading for at the current time (NAN: none). */
double cvt_sim_ratio_target(const struct cvt_sim *sim);

/* The state at the current time, with geometry. */
void cvt_sim_point(struct cvt_sim *sim, struct cvt_point *pt);

/* Solver work so far (over all restarts). */
/* A note for the user once (NULL: none new): a segment of 10000 steps
 * without an event, and what limits its step. */
const char *cvt_sim_note(struct cvt_sim *sim);
long cvt_sim_steps(const struct cvt_sim *sim);
/* A budget on the run's steps in all (0: none but cvt_sim_advance's own
 * per advance): a step beyond it fails the advance with "more than N
 * steps in the run" (the fit's runs: a point whose run would take far
 * longer than the start's is a failed evaluation, not a hang). */
void cvt_sim_set_step_limit(struct cvt_sim *sim, long max_steps);
long cvt_sim_rhs_evals(const struct cvt_sim *sim);

/*
 * Relative error of the energy balance of doc/MODEL.md "Energy ledger" at
 * the current time: max(0, |imbalance| - R) / max(E_e, |d stored|, 1 J), R
 * the bound of what rounding alone moves the stored energies. Stored-energy
 * jumps caused by parameter changes mid-run (kt, Jf, Jv) count as work done
 * on the system.
 */
double cvt_sim_energy_residual(struct cvt_sim *sim);

#endif
