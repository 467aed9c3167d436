#include "cvtbench/analysis/summary.h"
#include "cvtbench/core/channels.h"
#include "cvtbench/core/constants.h"
#include "cvtbench/core/strbuf.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* The channels the keys reduce: their formulas and units are the channel
 * table's, read once. */
typedef double (*channel_fn)(const struct cvt_point *pt);
static channel_fn ch_torque, ch_twist, ch_power_wheel, ch_belt_use, ch_v_kmh;
/* the clutch's state (0 open, 1 slipping, 2 locked; -1: no clutch), the
 * belt's on a clutch primary (belt_slip is the same quantity): a row, so
 * the clutch's point fields are not the summary's to know */
static const struct cvt_channel_info *ch_clutch_state;

static channel_fn channel_get(const char *name)
{
	return cvt_channel_table(NULL)[cvt_channel_find(name)].get;
}

void cvt_summary_init(struct cvt_summary *s)
{
	if (!ch_torque) {
		ch_twist = channel_get("twist");
		ch_power_wheel = channel_get("power_wheel");
		ch_torque = channel_get("torque");
		ch_belt_use = channel_get("belt_use");
		ch_v_kmh = channel_get("v_kmh");
		ch_clutch_state = cvt_channel_table(NULL) + cvt_channel_find("clutch_state");
	}
	memset(s, 0, sizeof *s);
	s->peak_torque = s->peak_twist = -INFINITY;
	s->min_twist = INFINITY;
	s->peak_power_wheel = -INFINITY;
	cvt_ramp_tracker_init(&s->ramp);
	cvt_history_init(&s->torque_hist, 0, CVT_SUMMARY_GRID, 0);
	cvt_history_init(&s->twist_hist, 0, CVT_SUMMARY_GRID, 0);
	s->analysis = 1;
	s->engage_rpm = s->t_lockup = s->launch_rpm = s->t_0_50 = s->t_100m = NAN;
	s->top_speed_kmh = s->belt_use_max = s->loss_belt_slip = NAN;
	s->loss_shift_friction = NAN;
	s->belt_slip_at = s->shift_friction_at = -1;
	s->reads = CVT_SUMMARY_READS_ALL;
	s->torque_peak.value = s->twist_peak.value = -INFINITY;
	s->belt_peak.value = s->speed_peak.value = -INFINITY;
	s->torque_peak.t = s->twist_peak.t = s->belt_peak.t = s->speed_peak.t = NAN;
}

/* The first time a rising quantity reaches level between two samples. */
static double crossing(double t0, double v0, double t1, double v1, double level)
{
	return v1 == v0 ? t1 : t0 + (level - v0) / (v1 - v0) * (t1 - t0);
}

static double rpm_of(const struct cvt_point *pt)
{
	return pt->y[CVT_Y_WF] * 60 / (2 * CVT_PI);
}

/* The mechanical CVT's first-time keys' share of a 1 ms sample. */
static void mechanical_sample(struct cvt_summary *s, const struct cvt_point *pt)
{
	double kmh = pt->v * 3.6, x = pt->y[CVT_Y_X];
	/* interpolated between neighbouring grid points only (the gate hands
	 * on the steps before a crossing too) */
	int follows = s->samples > 0 && pt->t - s->prev_t < 1.5 * CVT_SUMMARY_GRID;
	if (follows && isnan(s->t_0_50) && kmh >= 50)
		s->t_0_50 = crossing(s->prev_t, s->prev_v, pt->t, kmh, 50);
	if (follows && isnan(s->t_100m) && x >= 100)
		s->t_100m = crossing(s->prev_t, s->prev_x, pt->t, x, 100);
	/* inside the launch (its ends are the gate's, exact) */
	if (s->launch && pt->t > s->launch_prev_t && (s->launch == 1 || pt->t < s->t_lockup)) {
		double rpm = rpm_of(pt);
		s->launch_sum += 0.5 * (rpm + s->launch_prev_rpm) * (pt->t - s->launch_prev_t);
		s->launch_prev_t = pt->t;
		s->launch_prev_rpm = rpm;
	}
	s->prev_t = pt->t;
	s->prev_v = kmh;
	s->prev_x = x;
}

/*
 * Once a step, at its end: whether the step's 1 ms samples can hold a
 * first-time key not found yet. A speed or distance within twice the last
 * step's change of its level asks for the step before the crossing too, so
 * that its crossing interpolates between neighbouring grid points.
 */
/* The launch's end: the last samples before the lock are in, the lock's
 * own point closes the sum. */
static void launch_close(struct cvt_summary *s)
{
	if (s->launch != 2)
		return;
	s->launch_sum += 0.5 * (s->lock_rpm + s->launch_prev_rpm) * (s->t_lockup - s->launch_prev_t);
	double span = s->t_lockup - s->launch_t0;
	s->launch_rpm = span > 0 ? s->launch_sum / span : s->lock_rpm;
	if (!(s->reads & CVT_SUMMARY_LAUNCH)) /* its samples were not read */
		s->launch_rpm = NAN;
	s->launch = 0;
}

/* The clutch's engagement and lock are located events where a step ends:
 * the first step end with the clutch carrying torque (locked) is the
 * engagement (the lock) itself, not the next grid sample. */
static void clutch_events(struct cvt_summary *s, const struct cvt_point *end)
{
	launch_close(s); /* the previous step's samples are in */
	double state = cvt_channel_value(ch_clutch_state, end);
	if (state >= 1 && isnan(s->engage_rpm)) {
		s->engage_rpm = rpm_of(end);
		s->launch = 1;
		s->launch_t0 = s->launch_prev_t = end->t;
		s->launch_prev_rpm = s->engage_rpm;
		s->launch_sum = 0;
	}
	if (state == 2 && isnan(s->t_lockup)) {
		s->t_lockup = end->t;
		s->lock_rpm = rpm_of(end);
		if (s->launch == 1)
			s->launch = 2;
	}
}

static int mechanical_gate(void *ctx, const struct cvt_point *end)
{
	struct cvt_summary *s = ctx;
	clutch_events(s, end);
	double kmh = end->v * 3.6, x = end->y[CVT_Y_X];
	double near_v = fmax(1, 2 * fabs(kmh - s->gate_kmh)), near_x = fmax(1, 2 * fabs(x - s->gate_x));
	int want = s->analysis || (s->launch && (s->reads & CVT_SUMMARY_LAUNCH)) ||
		   (isnan(s->t_0_50) && kmh >= 50 - near_v) || (isnan(s->t_100m) && x >= 100 - near_x);
	s->gate_kmh = kmh;
	s->gate_x = x;
	return want;
}

/* The analysis keys' share of a 1 ms sample. */
static void analysis_sample(struct cvt_summary *s, const struct cvt_point *pt)
{
	double twist = ch_twist(pt);
	if (twist < s->min_twist)
		s->min_twist = twist;
	double pw = ch_power_wheel(pt);
	if (pw > s->peak_power_wheel)
		s->peak_power_wheel = pw;
	cvt_ramp_tracker_add(&s->ramp, pt->t, pt->ratio, pt->ratio_rate);
	if (!s->no_history) {
		if (s->samples == 0) {
			cvt_history_init(&s->torque_hist, pt->t, CVT_SUMMARY_GRID, 0);
			cvt_history_init(&s->twist_hist, pt->t, CVT_SUMMARY_GRID, 0);
		}
		cvt_history_push(&s->torque_hist, ch_torque(pt));
		cvt_history_push(&s->twist_hist, twist);
	}
}

void cvt_summary_release(struct cvt_summary *s)
{
	cvt_history_free(&s->torque_hist);
	cvt_history_free(&s->twist_hist);
}

/* The mechanical keys' means and extremes (NaN when the run lacks the part
 * or never got there). */
static void mechanical_finish(struct cvt_summary *s)
{
	launch_close(s);
	if (!s->mechanical) {
		s->engage_rpm = s->t_lockup = s->launch_rpm = s->t_0_50 = s->t_100m = NAN;
		s->top_speed_kmh = s->shift_rpm_mean = s->belt_use_max = NAN;
		s->loss_shift_friction = NAN;
		return;
	}
	s->shift_rpm_mean = s->shift_time > 0 ? s->shift_angle / s->shift_time * 60 / (2 * CVT_PI) : NAN;
	s->top_speed_kmh = s->speed_peak.value > -INFINITY ? s->speed_peak.value : NAN;
	s->belt_use_max = s->has_variator && s->belt_peak.value > -INFINITY ? s->belt_peak.value : NAN;
}

/* settle_time and osc_freq_hz from the histories (NaN when not kept). */
static void analysis_finish(struct cvt_summary *s)
{
	if (!s->analysis) {
		s->min_twist = s->peak_power_wheel = s->t_ramp_end = NAN;
		s->energy_recovered = s->energy_engine = s->loss_cvt = s->loss_damper = NAN;
		s->loss_belt_slip = NAN;
		s->settle_time = s->osc_freq_hz = NAN;
		cvt_summary_release(s);
		return;
	}
	s->t_ramp_end = cvt_ramp_end(&s->ramp);
	s->energy_recovered = s->recovered_ledger;
	s->settle_time = s->osc_freq_hz = NAN;
	const struct cvt_history *th = &s->torque_hist, *eh = &s->twist_hist;
	if (!s->no_history && !th->failed && !eh->failed && th->n > 0) {
		s->settle_time = cvt_settle_time(th->v, th->n, cvt_history_time(th, 0),
						 cvt_history_step(th), s->peak_torque,
						 s->final_torque, 0.05);
		double f;
		if (cvt_oscillation_frequency(eh->v, eh->n, cvt_history_step(eh), &f, NULL) == 0)
			s->osc_freq_hz = f;
	}
	cvt_summary_release(s);
}

static void on_sample(void *ctx, const struct cvt_point *pt)
{
	struct cvt_summary *s = ctx;
	/* the peaks come from the screened peak trackers (cvt_sim_add_peak):
	 * this 1 ms sampler runs only for the analysis and mechanical keys */
	if (s->analysis)
		analysis_sample(s, pt);
	if (s->mechanical)
		mechanical_sample(s, pt);
	s->samples++;
}

int cvt_belt_watch_attach(struct cvt_belt_watch *w, struct cvt_sim *sim, struct cvt_error *err)
{
	if (!ch_belt_use)
		ch_belt_use = channel_get("belt_use");
	const struct cvt_params *p = cvt_sim_params(sim);
	w->on = p->ratio_law == CVT_LAW_FORCES || p->belt_check;
	w->clutch = cvt_belt_note_kind(p);
	w->peak.value = -INFINITY;
	w->peak.t = NAN;
	return w->on ? cvt_sim_add_peak(sim, CVT_SUMMARY_GRID, ch_belt_use, &w->peak, err) : 0;
}

/* With clutch primary the primary's slip is modelled (doc/MODEL.md "Belt
 * slip and primary engagement"): its term of belt_use stays at or below 1,
 * so a use above 1 is the secondary's, whose grip is assumed. */
int cvt_belt_use_over(double use)
{
	return use > 1 + 8 * DBL_EPSILON;
}

int cvt_belt_note_kind(const struct cvt_params *p)
{
	return p->belt_slip ? CVT_BELT_NOTE_SHOE_SLIP : p->clutch;
}

int cvt_belt_over_text(double value, double t, int clutch, char *buf, size_t size)
{
	if (!cvt_belt_use_over(value))
		return 0;
	if (clutch == CVT_CLUTCH_PRIMARY || clutch == CVT_BELT_NOTE_SHOE_SLIP)
		snprintf(buf, size, "belt_use reaches %.6g at t = %.6g s (> 1: the belt would slip on the "
			 "secondary; %s models the primary's slip, not the secondary's: the "
			 "results assume the secondary grips)", value, t,
			 clutch == CVT_CLUTCH_PRIMARY ? "clutch primary" : "belt_slip on");
	else
		snprintf(buf, size, "belt_use reaches %.6g at t = %.6g s (> 1: the belt would slip; with "
			 "clutch %s belt slip is not modelled, the results assume it grips; %s models it "
			 "on the primary)", value, t, clutch == CVT_CLUTCH_SHOE ? "shoe" : "off",
			 clutch == CVT_CLUTCH_SHOE ? "belt_slip on" : "clutch primary");
	return 1;
}

int cvt_belt_watch_text(const struct cvt_belt_watch *w, char *buf, size_t size)
{
	return w->on && cvt_belt_over_text(w->peak.value, w->peak.t, w->clutch, buf, size);
}

/* The index of a component's ledger term in struct cvt_point.ledger (-1: none). */
int cvt_summary_attach(struct cvt_summary *s, struct cvt_sim *sim, struct cvt_error *err)
{
	if (((s->reads & CVT_SUMMARY_PEAK_TORQUE) &&
	     cvt_sim_add_peak(sim, CVT_SUMMARY_GRID, ch_torque, &s->torque_peak, err)) ||
	    ((s->reads & CVT_SUMMARY_PEAK_TWIST) &&
	     cvt_sim_add_peak(sim, CVT_SUMMARY_GRID, ch_twist, &s->twist_peak, err)))
		return -1;
	const struct cvt_params *p = cvt_sim_params(sim);
	s->mechanical = cvt_params_mechanical(p);
	/* the belt's use needs the variator's forces at every point: a screened
	 * tracker evaluates few of them (the 1 ms grid of all of them was 69 %
	 * of the scooter's launch) */
	s->has_variator = p->ratio_law == CVT_LAW_FORCES || p->belt_check;
	s->clutch = cvt_belt_note_kind(p);
	s->shift_time_at = cvt_model_find_state(cvt_sim_model(sim), "shift_time");
	s->shift_angle_at = cvt_model_find_state(cvt_sim_model(sim), "shift_angle");
	s->belt_slip_at = cvt_model_find_ledger(cvt_sim_model(sim), "belt slip loss");
	s->shift_friction_at = cvt_model_find_ledger(cvt_sim_model(sim), "shift friction loss");
	if (s->mechanical && s->has_variator && (s->reads & CVT_SUMMARY_PEAK_BELT) &&
	    cvt_sim_add_peak(sim, CVT_SUMMARY_GRID, ch_belt_use, &s->belt_peak, err))
		return -1;
	if (s->mechanical && (s->reads & CVT_SUMMARY_PEAK_SPEED) && cvt_sim_add_reach(sim, ch_v_kmh, &s->speed_peak, err))
		return -1;
	if (!s->analysis && !s->mechanical)
		return 0;
	/* the mechanical keys read only speeds and modes, and only in the
	 * steps where a first-time key can be found (mechanical_gate) */
	unsigned flags = s->analysis ? CVT_SAMPLE_LIGHT : CVT_SAMPLE_MOTION;
	if (cvt_sim_add_sampler(sim, CVT_SUMMARY_GRID, flags, on_sample, s, err))
		return -1;
	return s->mechanical ? cvt_sim_gate_sampler(sim, mechanical_gate, err) : 0;
}


void cvt_summary_finish(struct cvt_summary *s, struct cvt_sim *sim)
{
	struct cvt_point pt;
	cvt_sim_point(sim, &pt);
	/* final values in the channels' own units (channels.h converts) */
	s->final_speed_kmh = channel_get("v_kmh")(&pt);
	s->final_primary_rpm = channel_get("n_p_rpm")(&pt);
	s->final_torque = ch_torque(&pt);
	s->distance = channel_get("dist")(&pt);
	s->energy_residual = cvt_sim_energy_residual(sim);
	s->steps = cvt_sim_steps(sim);
	s->rhs_evals = cvt_sim_rhs_evals(sim);
	s->energy_engine = pt.ledger[CVT_L_ENGINE];
	/* integrated with the motion, as the losses (doc/MODEL.md "Energy ledger") */
	s->recovered_ledger = pt.ledger[CVT_L_RECOVERED];
	/* in dissipative mode every step checked that no loss is below its
	 * rounding (sim.c): what is left below zero is rounding, and reads 0 */
	int dissipative = cvt_sim_params(sim)->eta_mode == CVT_ETA_DISSIPATIVE;
	s->loss_cvt = dissipative && pt.ledger[CVT_L_CVT] < 0 ? 0 : pt.ledger[CVT_L_CVT];
	s->loss_damper = pt.ledger[CVT_L_DAMPER] < 0 ? 0 : pt.ledger[CVT_L_DAMPER];
	/* no belt that can slip loses nothing in slip */
	s->loss_belt_slip = s->belt_slip_at >= 0 ? pt.ledger[s->belt_slip_at] : 0;
	s->peak_torque = s->torque_peak.value;
	s->t_peak_torque = s->torque_peak.t;
	s->peak_twist = s->twist_peak.value;
	s->t_peak_twist = s->twist_peak.t;
	if (s->shift_time_at >= 0 && s->shift_angle_at >= 0) {
		s->shift_time = pt.y[s->shift_time_at];
		s->shift_angle = pt.y[s->shift_angle_at];
	}
	/* >= 0 term by term: what is below is rounding, as for the losses */
	if (s->shift_friction_at >= 0)
		s->loss_shift_friction = fmax(0, pt.ledger[s->shift_friction_at]);
	mechanical_finish(s);
	analysis_finish(s);
}

/* Where a key means something: its text (params --metrics' column) and the
 * same as a predicate on the parameters (the workbench's summary shows
 * only the keys that apply), one pair a configuration so the two agree. */
static int with_clutch(const struct cvt_params *p) { return p->clutch != CVT_CLUTCH_OFF; }
static int with_forces(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_FORCES; }
static int with_schedule(const struct cvt_params *p) { return p->ratio_law == CVT_LAW_SCHEDULE; }
static int with_mechanical(const struct cvt_params *p) { return cvt_params_mechanical(p); }
static int with_variator(const struct cvt_params *p) { return cvt_params_variator(p); }
static int with_belt_slip(const struct cvt_params *p) { return p->clutch == CVT_CLUTCH_PRIMARY || p->belt_slip; }
static int torque_step(const struct cvt_params *p) { return !cvt_params_mechanical(p); }
#define EVERY_RUN "every run", NULL
#define CLUTCH "clutch shoe or primary", with_clutch
#define FORCES "ratio_law forces", with_forces
#define SCHEDULE_RAMP "ratio_law schedule (a ratio ramp)", with_schedule
#define MECHANICAL_CVT "the mechanical CVT", with_mechanical
#define VARIATOR "ratio_law forces or belt_check on", with_variator
#define BELT_SLIP "every run (clutch primary or belt_slip on)", with_belt_slip
#define TORQUE_STEP "a torque step (the study), not a launch", torque_step
#define KEY(n, u, h, ch, fl, ap) { #n, u, h, 0, get_##n, fl, ch, ap }
#define STUDY 0u
#define ANALYSIS CVT_KEY_ANALYSIS
#define HISTORY (CVT_KEY_ANALYSIS | CVT_KEY_HISTORY)
#define MECHANICAL CVT_KEY_MECHANICAL
#define GETTER(field) \
	static double get_##field(const struct cvt_summary *s) { return (double)s->field; }
GETTER(peak_torque)
GETTER(t_peak_torque)
GETTER(peak_twist)
GETTER(t_peak_twist)
GETTER(final_speed_kmh)
GETTER(final_primary_rpm)
GETTER(final_torque)
GETTER(distance)
GETTER(energy_residual)
GETTER(steps)
GETTER(rhs_evals)
GETTER(min_twist)
GETTER(peak_power_wheel)
GETTER(t_ramp_end)
GETTER(settle_time)
GETTER(osc_freq_hz)
GETTER(energy_engine)
GETTER(energy_recovered)
GETTER(loss_cvt)
GETTER(loss_damper)
GETTER(engage_rpm)
GETTER(t_lockup)
GETTER(launch_rpm)
GETTER(shift_rpm_mean)
GETTER(top_speed_kmh)
GETTER(t_0_50)
GETTER(t_100m)
GETTER(belt_use_max)
GETTER(loss_belt_slip)
GETTER(loss_shift_friction)

/* doc/MODEL.md "Outputs"'s keys in its order, then the analysis keys. */
static const struct cvt_summary_key keys[] = {
	KEY(peak_torque, "N*m", "largest wheel-shaft torque T_s on the 1 ms grid", "torque", STUDY, EVERY_RUN),
	KEY(t_peak_torque, "s", "time of peak_torque (first, if repeated)", NULL, STUDY, EVERY_RUN),
	KEY(peak_twist, "rad", "largest twist on the 1 ms grid", "twist", STUDY, EVERY_RUN),
	KEY(t_peak_twist, "s", "time of peak_twist", NULL, STUDY, EVERY_RUN),
	KEY(final_speed_kmh, "km/h", "vehicle velocity at the end", "v_kmh", STUDY, EVERY_RUN),
	KEY(final_primary_rpm, "rpm", "primary speed at the end", "n_p_rpm", STUDY, EVERY_RUN),
	KEY(final_torque, "N*m", "T_s at the end", "torque", STUDY, EVERY_RUN),
	KEY(distance, "m", "distance travelled", "dist", STUDY, EVERY_RUN),
	KEY(energy_residual, "-", "relative error of the energy balance", NULL, STUDY, EVERY_RUN),
	{ "steps", "-", "integrator steps over all restarts", 1, get_steps, STUDY, NULL, EVERY_RUN },
	{ "rhs_evals", "-", "right-hand-side evaluations", 1, get_rhs_evals, STUDY, NULL, EVERY_RUN },
	/* analysis keys (man/cvtbench.1 METRICS): computed when asked */
	KEY(min_twist, "rad", "smallest twist on the 1 ms grid", "twist", ANALYSIS, EVERY_RUN),
	KEY(peak_power_wheel, "W", "largest wheel power T_s wv on the 1 ms grid", "power_wheel", ANALYSIS, EVERY_RUN),
	KEY(t_ramp_end, "s", "end of the last ratio ramp (nan: still moving at the end)", NULL, ANALYSIS, SCHEDULE_RAMP),
	KEY(settle_time, "s", "last time |T_s - final_torque| exceeds 5 % of |peak_torque - final_torque|", NULL, HISTORY, TORQUE_STEP),
	KEY(osc_freq_hz, "Hz", "dominant frequency of twist after its first peak (spectrum of its rate)", NULL, HISTORY, TORQUE_STEP),
	KEY(energy_engine, "J", "engine work", NULL, ANALYSIS, EVERY_RUN),
	KEY(energy_recovered, "J", "energy into the flywheel while the wheel drives it", NULL, ANALYSIS, EVERY_RUN),
	KEY(loss_cvt, "J", "energy lost in the CVT", NULL, ANALYSIS, EVERY_RUN),
	KEY(loss_damper, "J", "energy lost in the torsional damper", NULL, ANALYSIS, EVERY_RUN),
	KEY(loss_belt_slip, "J", "energy lost in the belt's slip on the primary (0 without clutch primary or belt_slip on)", NULL, ANALYSIS, BELT_SLIP),
	/* the mechanical CVT (doc/MODEL.md "Mechanical CVT channels and summary
	 * keys"; nan: never reached) */
	KEY(engage_rpm, "rpm", "engine rpm when the clutch first carries torque", NULL, MECHANICAL, CLUTCH),
	KEY(t_lockup, "s", "first time the clutch locks", NULL, MECHANICAL, CLUTCH),
	KEY(launch_rpm, "rpm", "time average of the engine rpm from the first clutch torque to the first lock-up", NULL, MECHANICAL, CLUTCH),
	KEY(shift_rpm_mean, "rpm", "time average of the engine rpm while the ratio is off both stops (forces law)", NULL, MECHANICAL, FORCES),
	KEY(top_speed_kmh, "km/h", "largest vehicle speed reached (within a step: the cubic through its ends)", "v_kmh", MECHANICAL, MECHANICAL_CVT),
	KEY(t_0_50, "s", "time from the start to 50 km/h", NULL, MECHANICAL, MECHANICAL_CVT),
	KEY(t_100m, "s", "time from the start to 100 m", NULL, MECHANICAL, MECHANICAL_CVT),
	KEY(belt_use_max, "-", "largest belt use (> 1: the belt slips)", NULL, MECHANICAL, VARIATOR),
	KEY(loss_shift_friction, "J", "energy lost to the shift friction (sheaves and cam; a part of loss_cvt)", NULL, MECHANICAL, FORCES),
};

_Static_assert(CVT_SUMMARY_STUDY_KEYS == 11, "doc/MODEL.md lists the study's eleven keys");

#define NKEYS (sizeof keys / sizeof keys[0])

const struct cvt_summary_key *cvt_summary_keys(size_t *n)
{
	if (n)
		*n = NKEYS;
	return keys;
}

const struct cvt_summary_key *cvt_summary_find(const char *name)
{
	for (size_t k = 0; k < NKEYS; k++)
		if (!strcmp(keys[k].name, name))
			return &keys[k];
	return NULL;
}

int cvt_summary_format_value(const struct cvt_summary_key *key, double v, char *buf, size_t size)
{
	if (key->is_count)
		return snprintf(buf, size, "%ld", (long)v);
	return snprintf(buf, size, "%.10g", v);
}

size_t cvt_summary_format_keys(const struct cvt_summary *s, const struct cvt_summary_key *const *ks,
			       size_t n, int units, char *buf, size_t size)
{
	struct cvt_strbuf b;
	cvt_strbuf_init_fixed(&b, buf, size);
	for (size_t k = 0; k < n; k++) {
		char value[64];
		cvt_summary_format_value(ks[k], ks[k]->get(s), value, sizeof value);
		int unit = units && strcmp(ks[k]->unit, "-");
		cvt_strbuf_addf(&b, "%s=%s%s%s\n", ks[k]->name, value, unit ? " " : "", unit ? ks[k]->unit : "");
	}
	return b.len;
}

size_t cvt_summary_format(const struct cvt_summary *s, char *buf, size_t size)
{
	const struct cvt_summary_key *all[NKEYS];
	size_t n = 0;
	for (size_t k = 0; k < NKEYS; k++)
		if (!(keys[k].flags & CVT_KEY_MECHANICAL) || s->mechanical)
			all[n++] = &keys[k];
	return cvt_summary_format_keys(s, all, n, 0, buf, size);
}

/* What a key reads (rhs_evals: all of it, so that it counts what a
 * summary's run evaluates: a tracker's points and the samples read the
 * method's extension, which costs evaluations). */
static unsigned key_reads(const struct cvt_summary_key *key)
{
	double (*get)(const struct cvt_summary *) = key->get;
	if (get == get_rhs_evals)
		return CVT_SUMMARY_READS_ALL;
	if (get == get_peak_torque || get == get_t_peak_torque || get == get_settle_time)
		return CVT_SUMMARY_PEAK_TORQUE;
	if (get == get_peak_twist || get == get_t_peak_twist)
		return CVT_SUMMARY_PEAK_TWIST;
	if (get == get_belt_use_max)
		return CVT_SUMMARY_PEAK_BELT;
	if (get == get_top_speed_kmh)
		return CVT_SUMMARY_PEAK_SPEED;
	if (get == get_launch_rpm)
		return CVT_SUMMARY_LAUNCH;
	return 0;
}

void cvt_summary_select(struct cvt_summary *s, const struct cvt_summary_key *const *ks, size_t n)
{
	s->analysis = 0;
	s->no_history = 1;
	s->reads = 0;
	for (size_t k = 0; k < n; k++) {
		s->analysis |= (ks[k]->flags & CVT_KEY_ANALYSIS) != 0;
		s->no_history &= !(ks[k]->flags & CVT_KEY_HISTORY);
		s->reads |= key_reads(ks[k]);
	}
}
