#include "cvtbench/core/model.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

void cvt_model_refresh(struct cvt_model *m)
{
	const struct cvt_params *p = &m->p;
	m->b_v = 0.5 * p->rho * p->cd * p->area * p->rw * p->rw * p->rw;
	m->T_roll = p->crr * p->mass * CVT_GRAVITY * p->rw;
	m->T_grade = p->mass * CVT_GRAVITY * sin(atan(p->grade)) * p->rw;
}

void cvt_model_init(struct cvt_model *m, const struct cvt_params *p)
{
	memset(m, 0, sizeof *m);
	m->p = *p;
	cvt_model_refresh(m);
	cvt_schedule_init(&m->sched, 0, p->ratio0, p->rate, CVT_TARGET_MAX, p->ratio_max);
	cvt_bump_cursor_init(&m->modes.bump, p->seed);
}

double cvt_model_rough_multiplier(const struct cvt_model *m, double x)
{
	return 1 + m->p.rough_amp * cvt_road_rough_noise(x, m->p.seed);
}

static double road_multiplier(const struct cvt_model *m, double x)
{
	switch (m->p.load) {
	case CVT_LOAD_ROUGH:
		return m->modes.road_floor ? 0 : cvt_model_rough_multiplier(m, x);
	case CVT_LOAD_IRREGULAR:
		if (!m->modes.in_bump)
			return 1;
		/* the raised cosine continued past the bump's edges: smooth within
		 * the segment, the edge itself is a root the simulator stops at */
		return 1 + m->p.bump_height * 0.5 *
			(1 - cos(2 * PI * (x - m->modes.bump.xj) / CVT_BUMP_LENGTH));
	default:
		return 1;
	}
}

static double engine_torque(const struct cvt_model *m, double wf)
{
	const struct cvt_params *p = &m->p;
	switch (p->engine) {
	case CVT_ENGINE_POWER:
		return p->Pmax / (m->modes.below_idle ? p->w_idle : wf);
	case CVT_ENGINE_TORQUE:
		return p->Tmax;
	default:
		return 0;
	}
}

/* The torques of section 1 at one instant, under the locked modes. */
struct torques {
	double i, eps_dot, T_s, T_p, T_e, T_bf, T_drag, T_ex, m_road;
};

static void torques(const struct cvt_model *m, double t, const double y[CVT_NY],
		    struct torques *q)
{
	const struct cvt_params *p = &m->p;
	double wf = y[CVT_Y_WF], wv = y[CVT_Y_WV];
	q->i = cvt_schedule_ratio(&m->sched, t);
	q->eps_dot = q->i * wf - wv;
	q->T_s = p->kt * y[CVT_Y_TWIST] + p->ct * q->eps_dot;
	if (p->eta_mode == CVT_ETA_DISSIPATIVE && m->modes.power_back)
		q->T_p = q->i * q->T_s * p->eta;
	else
		q->T_p = q->i * q->T_s / p->eta;
	q->T_e = engine_torque(m, wf);
	q->T_bf = p->bf * wf * (p->bf_law == CVT_BF_QUADRATIC ? fabs(wf) : 1);
	if (m->modes.stalled) /* held: the CVT passes what holds the flywheel */
		q->T_p = q->T_e - q->T_bf;
	q->T_drag = m->b_v * wv * fabs(wv);
	q->m_road = road_multiplier(m, y[CVT_Y_X]);
	q->T_ex = m->T_roll * q->m_road * tanh(p->rw * wv / CVT_V_EPS) + m->T_grade;
}

int cvt_model_rhs(const struct cvt_model *m, double t, const double y[CVT_NY],
		  double dy[CVT_NY])
{
	const struct cvt_params *p = &m->p;
	struct torques q;
	torques(m, t, y, &q);
	double wf = y[CVT_Y_WF], wv = y[CVT_Y_WV];
	dy[CVT_Y_TWIST] = q.eps_dot;
	dy[CVT_Y_WF] = m->modes.stalled ? 0 : (q.T_e - q.T_bf - q.T_p) / p->Jf;
	dy[CVT_Y_WV] = (q.T_s - q.T_drag - q.T_ex) / p->Jv;
	dy[CVT_Y_X] = p->rw * wv;
	dy[CVT_Y_E_ENGINE] = q.T_e * wf;
	dy[CVT_Y_L_FLYWHEEL] = q.T_bf * wf;
	dy[CVT_Y_L_CVT] = wf * (q.T_p - q.i * q.T_s);
	dy[CVT_Y_L_DAMPER] = p->ct * q.eps_dot * q.eps_dot;
	dy[CVT_Y_L_DRAG] = q.T_drag * wv;
	dy[CVT_Y_W_ROAD] = q.T_ex * wv;
	for (int k = 0; k < CVT_NY; k++)
		if (!isfinite(dy[k]))
			return 1;
	return 0;
}

double cvt_model_shaft_torque(const struct cvt_model *m, double t, const double y[CVT_NY])
{
	double i = cvt_schedule_ratio(&m->sched, t);
	return m->p.kt * y[CVT_Y_TWIST] + m->p.ct * (i * y[CVT_Y_WF] - y[CVT_Y_WV]);
}

void cvt_model_lock_modes(struct cvt_model *m, double t, const double y[CVT_NY])
{
	/* the power's direction, not T_s's sign: with the flywheel turning
	 * backwards (a roll-back) positive T_s carries power to the flywheel */
	double power = cvt_model_shaft_torque(m, t, y) * y[CVT_Y_WF];
	if (power != 0)
		m->modes.power_back = power < 0;
	if (y[CVT_Y_WF] == 0) {
		double above, below;
		cvt_model_stall_balance(m, t, y, &above, &below);
		m->modes.stalled = above < 0 && below > 0;
	} else {
		m->modes.stalled = 0;
	}
	if (m->p.engine == CVT_ENGINE_POWER && y[CVT_Y_WF] != m->p.w_idle)
		m->modes.below_idle = y[CVT_Y_WF] < m->p.w_idle;
	if (m->p.load == CVT_LOAD_ROUGH && m->p.rough_clip) {
		double mr = cvt_model_rough_multiplier(m, y[CVT_Y_X]);
		if (mr != 0)
			m->modes.road_floor = mr < 0;
	} else {
		m->modes.road_floor = 0;
	}
	if (m->p.load == CVT_LOAD_IRREGULAR) {
		double x = y[CVT_Y_X];
		if (m->modes.bump.seed != m->p.seed)
			cvt_bump_cursor_init(&m->modes.bump, m->p.seed);
		cvt_bump_cursor_seek(&m->modes.bump, x);
		m->modes.in_bump = m->modes.bump.j > 0 && x - m->modes.bump.xj < CVT_BUMP_LENGTH;
	} else {
		m->modes.in_bump = 0;
	}
}

void cvt_model_initial_state(struct cvt_model *m, double y[CVT_NY])
{
	const struct cvt_params *p = &m->p;
	memset(y, 0, CVT_NY * sizeof y[0]);
	y[CVT_Y_WF] = p->w0;
	y[CVT_Y_WV] = p->ratio0 * p->w0;
	cvt_model_lock_modes(m, 0, y);
	/* spring preloaded for the road load and drag at t = 0 */
	struct torques q;
	torques(m, 0, y, &q);
	y[CVT_Y_TWIST] = (q.T_ex + q.T_drag) / p->kt;
	cvt_model_lock_modes(m, 0, y);
}

void cvt_model_point(const struct cvt_model *m, double t, const double y[CVT_NY],
		     int with_geometry, struct cvt_point *pt)
{
	struct torques q;
	torques(m, t, y, &q);
	pt->t = t;
	memcpy(pt->y, y, sizeof pt->y);
	pt->ratio = q.i;
	pt->ratio_rate = cvt_schedule_ratio_rate(&m->sched, t);
	pt->twist_rate = q.eps_dot;
	pt->v = m->p.rw * y[CVT_Y_WV];
	pt->T_s = q.T_s;
	pt->T_p = q.T_p;
	pt->T_e = q.T_e;
	pt->T_bf = q.T_bf;
	pt->T_ex = q.T_ex;
	pt->T_drag = q.T_drag;
	pt->m_road = q.m_road;
	pt->has_geometry = 0;
	pt->geom.delta = pt->geom.rp = pt->geom.rs = pt->rp_dot = pt->rs_dot = pt->vax_p = pt->vax_s = NAN;
	if (with_geometry && cvt_geometry_solve(m->p.a, m->p.L, q.i, &pt->geom, NULL) == 0) {
		pt->has_geometry = 1;
		cvt_geometry_rates(&pt->geom, pt->ratio_rate, &pt->rp_dot, &pt->rs_dot);
		double tan_alpha = tan(m->p.alpha);
		pt->vax_p = 2 * pt->rp_dot * tan_alpha;
		pt->vax_s = 2 * pt->rs_dot * tan_alpha;
	}
}

double cvt_model_stored_energy(const struct cvt_model *m, const double y[CVT_NY])
{
	const struct cvt_params *p = &m->p;
	double wf = y[CVT_Y_WF], wv = y[CVT_Y_WV], e = y[CVT_Y_TWIST];
	return 0.5 * (p->Jf * wf * wf + p->Jv * wv * wv + p->kt * e * e);
}

void cvt_model_point_light(const struct cvt_model *m, double t, const double y[CVT_NY],
			   struct cvt_point *pt)
{
	const struct cvt_params *p = &m->p;
	pt->t = t;
	memcpy(pt->y, y, sizeof pt->y);
	pt->ratio = cvt_schedule_ratio(&m->sched, t);
	pt->ratio_rate = cvt_schedule_ratio_rate(&m->sched, t);
	pt->twist_rate = pt->ratio * y[CVT_Y_WF] - y[CVT_Y_WV];
	pt->T_s = p->kt * y[CVT_Y_TWIST] + p->ct * pt->twist_rate;
	pt->v = p->rw * y[CVT_Y_WV];
	if (m->modes.stalled)
		pt->T_p = engine_torque(m, y[CVT_Y_WF]) - p->bf * y[CVT_Y_WF];
	else
		pt->T_p = pt->ratio * pt->T_s *
			  (p->eta_mode == CVT_ETA_DISSIPATIVE && m->modes.power_back ? p->eta : 1 / p->eta);
	pt->T_e = pt->T_bf = pt->T_ex = pt->T_drag = pt->m_road = NAN;
	pt->has_geometry = 0;
}

double cvt_model_damping_rate(const struct cvt_model *m, double ratio_now)
{
	const struct cvt_params *p = &m->p;
	double i = p->ratio_max > ratio_now ? p->ratio_max : ratio_now;
	double inv_J = 1 / p->Jv + i * i / (p->eta * p->Jf);
	return p->ct * inv_J;
}

void cvt_model_stall_balance(const struct cvt_model *m, double t, const double y[CVT_NY],
			     double *above, double *below)
{
	const struct cvt_params *p = &m->p;
	double i = cvt_schedule_ratio(&m->sched, t);
	double T_s = p->kt * y[CVT_Y_TWIST] + p->ct * (i * 0 - y[CVT_Y_WV]);
	/* at rest the power engine is below its idle speed; T_bf(0) = 0 */
	double T_e = p->engine == CVT_ENGINE_POWER ? p->Pmax / p->w_idle :
		     p->engine == CVT_ENGINE_TORQUE ? p->Tmax : 0;
	double forward = i * T_s / p->eta, back = p->eta_mode == CVT_ETA_DISSIPATIVE ? i * T_s * p->eta : forward;
	/* just above zero speed power flows to the wheel iff T_s >= 0 */
	*above = T_e - (T_s >= 0 ? forward : back);
	*below = T_e - (T_s >= 0 ? back : forward);
}
