#include "cvtbench/core/variator.h"
#include "cvtbench/core/numfmt.h"

#include <math.h>

#define PI 3.14159265358979323846

int cvt_variator_init(struct cvt_variator *v, const struct cvt_variator_spec *s,
		      struct cvt_error *err)
{
	if (!(s->alpha > 0 && s->alpha < PI / 2))
		return cvt_error_set(err, "groove half angle %g deg must lie in (0, 90)", s->alpha * 180 / PI);
	if (!(s->ratio_min > 0 && s->ratio_min < s->ratio_max))
		return cvt_error_set(err, "ratio range %s .. %s must be positive and increasing",
				     cvt_num(s->ratio_min).s, cvt_num(s->ratio_max).s);
	if (s->n_rollers < 1 || !(s->m_roller > 0))
		return cvt_error_set(err, "rollers: %d of %g g, need at least one of positive mass",
				     s->n_rollers, s->m_roller * 1e3);
	if (!(s->r_roller0 > 0) || !(s->ramp_travel > 0))
		return cvt_error_set(err, "roller radius %g mm and ramp travel %g mm must be positive",
				     s->r_roller0 * 1e3, s->ramp_travel * 1e3);
	if (!(s->phi_0 > 0 && s->phi_0 < PI / 2 && s->phi_1 > 0 && s->phi_1 < PI / 2))
		return cvt_error_set(err, "ramp angles %g, %g deg must lie in (0, 90)",
				     s->phi_0 * 180 / PI, s->phi_1 * 180 / PI);
	if (s->kappa != 0 && !(s->r_cam > 0 && s->theta_cam > 0 && s->theta_cam < PI / 2))
		return cvt_error_set(err, "torque cam needs a positive radius and a helix angle in (0, 90) deg");
	if (!(s->F_fric_p >= 0) || !(s->F_fric_s >= 0))
		return cvt_error_set(err, "sheave friction F_fric_p = %s N, F_fric_s = %s N must not be negative",
				     cvt_num(s->F_fric_p).s, cvt_num(s->F_fric_s).s);
	/* the wedge with friction pushes 1/tan(theta - rho): at mu >= tan
	 * theta the cam cannot be driven open (doc/MODEL.md "Shift friction
	 * and hysteresis") */
	/* a helix table's cubic never leaves its knots' range: its smallest
	 * angle is the steepest wedge */
	double theta_min = s->theta_cam;
	const char *angle = "theta_cam";
	if (s->helix.n >= 2) {
		theta_min = s->helix.y[0];
		for (int k = 1; k < s->helix.n; k++)
			theta_min = fmin(theta_min, s->helix.y[k]);
		angle = "helix_profile's smallest angle";
	}
	if (!(s->mu_cam >= 0) || (s->mu_cam > 0 && !(s->mu_cam < tan(theta_min))))
		return cvt_error_set(err, "mu_cam = %s is out of range: allowed [0, tan(%s)) = [0, %s) "
				     "(at mu_cam >= tan(%s) the torque cam self-locks)",
				     cvt_num(s->mu_cam).s, angle, cvt_num(tan(theta_min)).s, angle);
	if (!(s->fric_static == 0 || s->fric_static >= 1))
		return cvt_error_set(err, "fric_static = %s is out of range: allowed [1, ...) (static friction "
				     "is at least the kinetic)", cvt_num(s->fric_static).s);
	if (s->mu_cam > 0 && s->fric_static > 1 && !(s->fric_static * s->mu_cam < tan(theta_min)))
		return cvt_error_set(err, "fric_static mu_cam = %s is out of range: allowed [0, tan(%s)) = "
				     "[0, %s) (the torque cam would self-lock at rest)",
				     cvt_num(s->fric_static * s->mu_cam).s, angle, cvt_num(tan(theta_min)).s);
	struct cvt_geometry lo, hi;
	if (cvt_geometry_solve(s->a, s->L, s->ratio_min, &lo, err) != 0 ||
	    cvt_geometry_solve(s->a, s->L, s->ratio_max, &hi, err) != 0)
		return -1;
	/* the stages of a step reach a little past the stops */
	double margin = 0.05 * (s->ratio_max - s->ratio_min);
	struct cvt_geometry_table table;
	if (cvt_geometry_table_init(&table, s->a, s->L, fmax(s->ratio_min - margin, 0.5 * s->ratio_min),
				    s->ratio_max + margin, NULL) != 0 &&
	    cvt_geometry_table_init(&table, s->a, s->L, s->ratio_min, s->ratio_max, err) != 0)
		return -1;
	v->geometry = table;
	v->s = *s;
	v->rp_min = lo.rp;
	v->rs_max = lo.rs;
	v->xp_max = 2 * tan(s->alpha) * (hi.rp - lo.rp);
	if (s->ramp_travel < CVT_RAMP_CORNER * v->xp_max) {
		/* a corner, not a ramp (doc/MODEL.md "Stiff corners"): straight
		 * at phi_1 from the stop on */
		v->s.phi_0 = s->phi_1;
	}
	v->k_ramp = (v->s.phi_1 - v->s.phi_0) / s->ramp_travel;
	v->tan_alpha = tan(s->alpha);
	v->cos_alpha = cos(s->alpha);
	v->tan_cam = tan(s->theta_cam);
	v->tan_phi_0 = tan(v->s.phi_0);
	v->tan_phi_1 = tan(s->phi_1);
	/* the locked clutch's fixed point evaluates these a few times a
	 * right-hand side: multiplications, not divisions */
	v->cam_per_torque = s->kappa == 0 ? 0 : s->kappa / (s->r_cam * v->tan_cam);
	v->capacity_per_force = 2 * s->mu_belt / v->cos_alpha;
	v->xs_max = 2 * v->tan_alpha * (lo.rs - hi.rs);
	if (cvt_variator_profiles_init(v, err) != 0)
		return -1;
	v->friction = cvt_variator_has_friction(v);
	return 0;
}

double cvt_variator_xp(const struct cvt_variator *v, double rp)
{
	return 2 * v->tan_alpha * (rp - v->rp_min);
}

double cvt_variator_xs(const struct cvt_variator *v, double rs)
{
	return 2 * v->tan_alpha * (v->rs_max - rs);
}

double cvt_ramp_angle(const struct cvt_variator *v, double x)
{
	double on_ramp = x < 0 ? 0 : x > v->s.ramp_travel ? v->s.ramp_travel : x;
	return v->s.phi_0 + v->k_ramp * on_ramp;
}

/* ln(sin phi / sin phi_0)/k, and its k -> 0 limit x cot phi_0 (the series
 * x cot phi_0 - x^2 k / (2 sin^2 phi_0) + ... is what log1p keeps accurate). */
static double ramp_rise(const struct cvt_variator *v, double x)
{
	double k = v->k_ramp;
	if (k == 0)
		return x / v->tan_phi_0;
	/* sin(phi0 + k x)/sin(phi0) - 1 = cos(kx) - 1 + sin(kx) cot(phi0) */
	double kx = k * x;
	double rel = -2 * sin(kx / 2) * sin(kx / 2) + sin(kx) / v->tan_phi_0;
	return log1p(rel) / k;
}

double cvt_ramp_radius(const struct cvt_variator *v, double x)
{
	double xmax = v->s.ramp_travel, r0 = v->s.r_roller0;
	if (x < 0)
		return r0 + x / v->tan_phi_0;
	if (x > xmax)
		return r0 + ramp_rise(v, xmax) + (x - xmax) / v->tan_phi_1;
	return r0 + ramp_rise(v, x);
}

/* Centrifugal thrust per unit roller mass and w^2: r_r cot phi. */
static double roller_lever(const struct cvt_variator *v, double x_p)
{
	if (v->profiled_primary) {
		double r, d;
		cvt_primary_lever(v, x_p, &r, &d);
		return r * d;
	}
	return cvt_ramp_radius(v, x_p) / tan(cvt_ramp_angle(v, x_p));
}

static double primary_spring(const struct cvt_variator *v, double x_p)
{
	return v->s.F_p0 + v->s.k_p * x_p;
}

double cvt_primary_force(const struct cvt_variator *v, double w_f, double x_p)
{
	return v->n_m * w_f * w_f * roller_lever(v, x_p) - primary_spring(v, x_p);
}

/* The helix angle at secondary travel x_s: the one place the cam's angle
 * is looked up (theta_cam, or helix_profile's table: cvt_helix_angle; for
 * the constant angle cvt_variator_init caches kappa / (r_cam tan theta_cam)
 * as cam_per_torque). */
static double cam_angle(const struct cvt_variator *v, double x_s)
{
	return cvt_helix_angle(v, x_s);
}

/* Axial force per unit drive torque, kappa / (r_cam tan(theta -/+ rho)),
 * rho = atan mu_cam (doc/MODEL.md "Shift friction and hysteresis"): with
 * t = tan theta, opening kappa (1 + mu t)/(r (t - mu)), closing kappa
 * (1 - mu t)/(r (t + mu)); written as the frictionless wedge plus its
 * friction share kappa mu (1 + t^2)/(r t (t -/+ mu)), which has no
 * cancellation at small mu. */
static double cam_per_torque(const struct cvt_variator *v, double x_s, int slide)
{
	if ((slide == 0 || v->s.mu_cam == 0) && v->s.helix.n < 2)
		return v->cam_per_torque;
	double t = tan(cam_angle(v, x_s)), mu = v->s.mu_cam;
	if (slide == 0 || mu == 0)
		return v->s.kappa / (v->s.r_cam * t);
	double share = v->s.kappa * mu * (1 + t * t) / (v->s.r_cam * t * (slide > 0 ? t - mu : t + mu));
	return v->s.kappa / (v->s.r_cam * t) + (slide > 0 ? share : -share);
}

double cvt_cam_force(const struct cvt_variator *v, double x_s, double T_2, int slide)
{
	return cam_per_torque(v, x_s, slide) * (T_2 > 0 ? T_2 : 0);
}

double cvt_secondary_force(const struct cvt_variator *v, double x_s, double T_2)
{
	if (v->profiled_secondary)
		return cvt_secondary_profiled_force(v, x_s, T_2);
	return v->s.F_s0 + v->s.k_s * x_s + cvt_cam_force(v, x_s, T_2, 0);
}

/* The roller mass whose thrust is F_p* (lever: n w_f^2 r_r cot phi). */
static double balancing_mass(const struct cvt_variator *v, const struct cvt_variator_state *st,
			     double lever)
{
	return lever > 0 ? (st->F_p_target + primary_spring(v, st->x_p)) / lever : 0;
}

/* What the secondary's travel alone decides (the helix's angle, the torsion
 * spring's torque, their springs' force), once per state: the locked
 * clutch's fixed point evaluates the torque terms several times at one
 * travel, and each would look up the helix table and the twist again. */
static void secondary_at(const struct cvt_variator *v, struct cvt_variator_state *st)
{
	st->sec_tan = tan(cam_angle(v, st->x_s));
	st->sec_f = 1 / (v->s.r_cam * st->sec_tan);
	st->sec_torsion = cvt_torsion_torque(v, st->x_s);
	/* cvt_secondary_profiled_force at T_2 = 0, from the terms just made */
	st->sec_springs = v->profiled_secondary ? v->s.F_s0 + v->s.k_s * st->x_s + st->sec_torsion * st->sec_f : NAN;
}

int cvt_variator_primary(const struct cvt_variator *v, double i, double w_f,
			 struct cvt_variator_state *st, struct cvt_error *err)
{
	if (cvt_geometry_solve_tabled(&v->geometry, i, &st->g, err) != 0)
		return -1;
	st->wrap_ratio = st->g.wrap_p / st->g.wrap_s;
	st->x_p = cvt_variator_xp(v, st->g.rp);
	st->x_s = cvt_variator_xs(v, st->g.rs);
	if (v->profiled_secondary || v->s.mu_cam > 0)
		secondary_at(v, st);
	st->sec_plain = v->profiled_secondary ? NAN : v->s.F_s0 + v->s.k_s * st->x_s;
	if (v->profiled_primary) {
		/* the lever n m w^2 r dr/dx as r/tan phi, phi the path's angle
		 * (doc/MODEL.md "Ramp, flyweight and helix profiles") */
		double d;
		cvt_primary_lever(v, st->x_p, &st->r_roller, &d);
		st->phi = atan2(1, d);
		st->tan_phi = 1 / d;
		st->F_p = v->n_m * w_f * w_f * (st->r_roller * d) - (v->s.F_p0 + v->s.k_p * st->x_p);
		return 0;
	}
	st->phi = cvt_ramp_angle(v, st->x_p);
	st->r_roller = cvt_ramp_radius(v, st->x_p);
	st->tan_phi = tan(st->phi);
	/* F_p of cvt_primary_force, with the ramp evaluated once */
	st->F_p = v->s.n_rollers * v->s.m_roller * w_f * w_f * (st->r_roller / st->tan_phi) -
		  (v->s.F_p0 + v->s.k_p * st->x_p);
	return 0;
}

int cvt_variator_eval(const struct cvt_variator *v, double i, double w_f, double T_2,
		      double T_p, int forces_law, struct cvt_variator_state *st,
		      struct cvt_error *err)
{
	if (cvt_variator_primary(v, i, w_f, st, err) != 0)
		return -1;
	cvt_variator_retorque(v, st, T_2, T_p, forces_law);
	cvt_variator_rebalance(v, st, w_f);
	return 0;
}

void cvt_variator_rebalance(const struct cvt_variator *v, struct cvt_variator_state *st, double w_f)
{
	int n = v->s.primary == CVT_PRIMARY_FLYWEIGHT ? v->s.n_fly : v->s.n_rollers;
	st->m_roller_eq = balancing_mass(v, st, n * w_f * w_f * st->r_roller / st->tan_phi);
}

void cvt_variator_retorque(const struct cvt_variator *v, struct cvt_variator_state *st,
			   double T_2, double T_p, int forces_law)
{
	cvt_variator_target(v, st, T_2);
	/* the rollers clamp the belt while they push a moving sheave; a held
	 * sheave (the schedule law, a stop, w_f = 0), or one the rollers no
	 * longer push (F_p <= 0: the belt pushes it open), is clamped by the
	 * belt's own reaction F_p* (doc/MODEL.md "Belt use") */
	double F_1 = forces_law && st->F_p > 0 ? st->F_p : st->F_p_target;
	st->T_cap1 = cvt_belt_capacity(v, F_1, st->g.rp);
	/* F_p* = Q F_s > 0 but for a secondary without spring or cam load
	 * (F_s0 = 0 at x_s = 0, T_2 <= 0): then neither pulley clamps, and a
	 * torque through an unclamped belt has no finite use */
	double use1 = st->T_cap1 > 0 ? fabs(T_p) / st->T_cap1 : (T_p != 0 ? INFINITY : 0);
	st->belt_use = fmax(use1, st->tau2);
}

enum cvt_ratio_stop cvt_ratio_stop_of(const struct cvt_variator *v, double i, double F_p,
				      double F_p_target)
{
	if (i <= v->s.ratio_min && F_p <= F_p_target)
		return CVT_STOP_MIN;
	if (i >= v->s.ratio_max && F_p >= F_p_target)
		return CVT_STOP_MAX;
	return CVT_STOP_NONE;
}

void cvt_variator_events(const struct cvt_variator *v, enum cvt_ratio_stop stop, double i,
			 double F_p, double F_p_target, double T_2,
			 double g[CVT_VARIATOR_EV_N])
{
	switch (stop) {
	case CVT_STOP_MIN:
		g[CVT_VARIATOR_EV_STOP_MIN] = F_p - F_p_target;
		g[CVT_VARIATOR_EV_STOP_MAX] = 1;
		break;
	case CVT_STOP_MAX:
		g[CVT_VARIATOR_EV_STOP_MIN] = 1;
		g[CVT_VARIATOR_EV_STOP_MAX] = F_p_target - F_p;
		break;
	default:
		g[CVT_VARIATOR_EV_STOP_MIN] = i - v->s.ratio_min;
		g[CVT_VARIATOR_EV_STOP_MAX] = v->s.ratio_max - i;
		break;
	}
	g[CVT_VARIATOR_EV_CAM] = v->s.kappa == 0 ? 1 : T_2;
}

int cvt_variator_has_friction(const struct cvt_variator *v)
{
	return v->s.F_fric_p > 0 || v->s.F_fric_s > 0 || (v->s.mu_cam > 0 && (v->s.kappa > 0 || v->s.k_torsion > 0));
}

/* The cam's friction share of its axial force, |F_cam(slide) - F_cam(0)|
 * = mu (1 + t^2) P / (t (t -/+ mu)), P = torque / r_cam, from the closed
 * form (no difference of two near values); the button carries the drive
 * torque's share on its drive face and the torsion spring's torque, which
 * presses the same face (doc/MODEL.md "Shift friction and hysteresis"). */
struct cam_wedge {
	double t, per_mu; /* tan theta at x_s; (1 + t^2) P / t, 0: no press */
};

static struct cam_wedge cam_wedge_at(const struct cvt_variator *v, const struct cvt_variator_state *st,
				     double T_2)
{
	struct cam_wedge w = { 1, 0 };
	if (v->s.mu_cam == 0)
		return w;
	double torque = v->s.kappa * (T_2 > 0 ? T_2 : 0) + st->sec_torsion;
	if (!(torque > 0))
		return w;
	w.t = st->sec_tan;
	w.per_mu = (1 + w.t * w.t) * torque / (v->s.r_cam * w.t);
	return w;
}

static double cam_friction(struct cam_wedge w, int slide, double mu)
{
	return w.per_mu == 0 ? 0 : mu * w.per_mu / (slide > 0 ? w.t - mu : w.t + mu);
}

void cvt_variator_band(const struct cvt_variator *v, struct cvt_variator_state *st, double T_2)
{
	/* the secondary's friction reaches the primary through the belt's
	 * thrust ratio Q, as F_s does (doc/MODEL.md "Shift friction and
	 * hysteresis") */
	double mu = v->s.mu_cam;
	struct cam_wedge w = cam_wedge_at(v, st, T_2);
	st->F_band_up = v->s.F_fric_p + st->Q * (v->s.F_fric_s + cam_friction(w, 1, mu));
	st->F_band_down = v->s.F_fric_p + st->Q * (v->s.F_fric_s + cam_friction(w, -1, mu));
	double s = v->s.fric_static;
	if (!(s > 1)) {
		st->F_hold_up = st->F_band_up;
		st->F_hold_down = st->F_band_down;
		return;
	}
	st->F_hold_up = s * v->s.F_fric_p + st->Q * (s * v->s.F_fric_s + cam_friction(w, 1, s * mu));
	st->F_hold_down = s * v->s.F_fric_p + st->Q * (s * v->s.F_fric_s + cam_friction(w, -1, s * mu));
}

double cvt_shift_rate_band(const struct cvt_variator *v, enum cvt_ratio_stop stop, int slide,
			   double w_f, const struct cvt_variator_state *st)
{
	if (stop != CVT_STOP_NONE || slide == 0)
		return 0;
	double band = slide > 0 ? st->F_band_up : -st->F_band_down;
	return v->s.k_shift * fabs(w_f) * (st->F_p - st->F_p_target - band) / fmax(st->F_p_target, 1.0);
}

double cvt_shift_friction_torque(const struct cvt_variator *v, const struct cvt_variator_state *st,
				 int slide, double di, double w_f)
{
	if (di == 0 || w_f == 0 || slide == 0)
		return 0;
	/* P_f = F_band |x_p'|, x_p' = 2 tan(alpha) (d r_p/d i) i' */
	double band = slide > 0 ? st->F_band_up : st->F_band_down;
	double power = band * fabs(2 * v->tan_alpha * st->g.drp_dratio * di);
	return power / w_f;
}

void cvt_friction_mode_of(const struct cvt_variator *v, double i, const struct cvt_variator_state *st,
			  enum cvt_ratio_stop *stop, int *slide)
{
	double d = st->F_p - st->F_p_target;
	*slide = 0;
	if (i <= v->s.ratio_min && d <= st->F_hold_up) {
		*stop = CVT_STOP_MIN;
	} else if (i >= v->s.ratio_max && -d <= st->F_hold_down) {
		*stop = CVT_STOP_MAX;
	} else {
		*stop = CVT_STOP_NONE;
		*slide = d > st->F_hold_up ? 1 : -d > st->F_hold_down ? -1 : 0;
	}
}

void cvt_friction_events(const struct cvt_variator *v, enum cvt_ratio_stop stop, int slide, double i,
			 const struct cvt_variator_state *st, double g_stop[2],
			 double g[CVT_FRICTION_EV_N])
{
	/* at rest the static edges, sliding the kinetic ones */
	int rest = stop != CVT_STOP_NONE || slide == 0;
	double d = st->F_p - st->F_p_target;
	double up = d - (rest ? st->F_hold_up : st->F_band_up);
	double down = -d - (rest ? st->F_hold_down : st->F_band_down);
	g_stop[0] = stop == CVT_STOP_MIN ? up : stop == CVT_STOP_MAX ? 1 : i - v->s.ratio_min;
	g_stop[1] = stop == CVT_STOP_MAX ? down : stop == CVT_STOP_MIN ? 1 : v->s.ratio_max - i;
	g[CVT_FRICTION_EV_SLIDE_UP] = up;
	g[CVT_FRICTION_EV_SLIDE_DOWN] = down;
}
