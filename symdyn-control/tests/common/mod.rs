//! Test helpers: a joint-space RK4 plant (the model's forward dynamics with the true parameters, torques applied
//! directly, no drives) and two reference trajectories (a smooth exciting Fourier motion and a point-to-point cycle
//! with labelled phases).

#![allow(dead_code)]

use symdyn_control::{Controller, Measurement, Phase, Reference, RobotModel, Trajectory};

/// One RK4 step of `q̈ = forward_dynamics(q, q̇, τ)` with `τ` held.
pub fn rk4_step<M: RobotModel<N, B>, const N: usize, const B: usize>(
    model: &M,
    truth: &[f64; B],
    q: &mut [f64; N],
    qd: &mut [f64; N],
    tau: &[f64; N],
    h: f64,
) {
    let f = |q: &[f64; N], qd: &[f64; N]| model.forward_dynamics(q, qd, tau, truth);
    let add = |a: &[f64; N], b: &[f64; N], k: f64| -> [f64; N] { std::array::from_fn(|j| a[j] + k * b[j]) };
    let a1 = f(q, qd);
    let (q2, qd2) = (add(q, qd, h / 2.0), add(qd, &a1, h / 2.0));
    let a2 = f(&q2, &qd2);
    let (q3, qd3) = (add(q, &qd2, h / 2.0), add(qd, &a2, h / 2.0));
    let a3 = f(&q3, &qd3);
    let (q4, qd4) = (add(q, &qd3, h), add(qd, &a3, h));
    let a4 = f(&q4, &qd4);
    for j in 0..N {
        q[j] += h / 6.0 * (qd[j] + 2.0 * qd2[j] + 2.0 * qd3[j] + qd4[j]);
        qd[j] += h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
    }
}

/// The result of a sampled-data run.
pub struct Run<const N: usize> {
    /// Largest |q_d − q| per joint after `settle` seconds.
    pub max_error: [f64; N],
    /// Largest |q_d − q| per joint over the last `tail` seconds.
    pub tail_error: [f64; N],
    /// Final positions.
    pub q: [f64; N],
}

/// Runs `controller` at period `dt` on the plant (`substeps` RK4 steps per period), starting on the reference.
#[allow(clippy::too_many_arguments)] // a test helper: the run's settings read best at the call
pub fn run<M: RobotModel<N, B>, C: Controller<N>, T: Trajectory<N>, const N: usize, const B: usize>(
    model: &M,
    truth: &[f64; B],
    controller: &mut C,
    trajectory: &T,
    dt: f64,
    substeps: usize,
    duration: f64,
    tail: f64,
) -> Run<N> {
    let start = trajectory.reference(0.0);
    let (mut q, mut qd) = (start.q, start.qd);
    let steps = (duration / dt).round() as usize;
    let mut max_error = [0.0_f64; N];
    let mut tail_error = [0.0_f64; N];
    for k in 0..steps {
        let t = k as f64 * dt;
        let reference = trajectory.reference(t);
        for j in 0..N {
            let e = (reference.q[j] - q[j]).abs();
            max_error[j] = max_error[j].max(e);
            if t >= duration - tail {
                tail_error[j] = tail_error[j].max(e);
            }
        }
        let tau = controller.step(t, dt, &Measurement { q, qd, current: None }, &reference);
        for _ in 0..substeps {
            rk4_step(model, truth, &mut q, &mut qd, &tau, dt / substeps as f64);
        }
        assert!(q.iter().chain(&qd).all(|x| x.is_finite()), "the plant diverged at t = {t}: q = {q:?}");
    }
    Run { max_error, tail_error, q }
}

/// A finite Fourier series per joint around a centre inside the limits: smooth and persistently exciting.
pub struct Fourier<const N: usize> {
    /// Centre position per joint.
    pub centre: [f64; N],
    /// Amplitudes per joint and harmonic.
    pub amplitude: [[f64; 3]; N],
    /// Fundamental angular frequency per joint (rad/s).
    pub omega: [f64; N],
}

impl<const N: usize> Trajectory<N> for Fourier<N> {
    fn duration(&self) -> f64 {
        f64::INFINITY
    }
    fn reference(&self, t: f64) -> Reference<N> {
        let mut r = Reference { q: self.centre, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Acceleration };
        for j in 0..N {
            for (h, a) in self.amplitude[j].iter().enumerate() {
                let w = self.omega[j] * (h + 1) as f64;
                // Sines only: q(0) = centre; the run starts on the reference, velocity included.
                r.q[j] += a * (w * t).sin();
                r.qd[j] += a * w * (w * t).cos();
                r.qdd[j] -= a * w * w * (w * t).sin();
            }
        }
        r
    }
}

/// The SCARA's exciting motion: centres inside the limits, joint 3 (prismatic, 0…0.2 m) around 0.1 m.
pub fn scara_fourier() -> Fourier<4> {
    Fourier {
        centre: [0.0, 0.3, 0.1, 0.0],
        amplitude: [[0.5, 0.2, 0.1], [0.6, 0.25, 0.1], [0.04, 0.02, 0.01], [0.8, 0.3, 0.2]],
        omega: [1.3, 1.7, 2.1, 2.9],
    }
}

/// A point-to-point cycle: every joint moves between waypoints on synchronised trapezoidal velocity profiles
/// (acceleration, constant velocity, deceleration), then stands still; the phases are labelled.
pub struct PointToPoint<const N: usize> {
    /// Waypoints visited in a loop.
    pub waypoints: Vec<[f64; N]>,
    /// Acceleration time of each move (s).
    pub t_acc: f64,
    /// Constant-velocity time of each move (s).
    pub t_cv: f64,
    /// Standstill time after each move (s).
    pub t_still: f64,
}

impl<const N: usize> Trajectory<N> for PointToPoint<N> {
    fn duration(&self) -> f64 {
        f64::INFINITY
    }
    fn reference(&self, t: f64) -> Reference<N> {
        let (ta, tc, ts) = (self.t_acc, self.t_cv, self.t_still);
        let segment = 2.0 * ta + tc + ts;
        let k = (t / segment).floor();
        let tau = t - k * segment;
        let n = self.waypoints.len();
        let from = self.waypoints[(k as usize) % n];
        let to = self.waypoints[(k as usize + 1) % n];
        let mut r = Reference { q: from, qd: [0.0; N], qdd: [0.0; N], phase: Phase::Standstill };
        for j in 0..N {
            let distance = to[j] - from[j];
            // Peak velocity v with distance = v (ta + tc); acceleration a = v / ta.
            let v = distance / (ta + tc);
            let a = v / ta;
            let (q, qd, qdd) = if tau < ta {
                (0.5 * a * tau * tau, a * tau, a)
            } else if tau < ta + tc {
                (0.5 * a * ta * ta + v * (tau - ta), v, 0.0)
            } else if tau < 2.0 * ta + tc {
                let d = tau - ta - tc;
                (0.5 * a * ta * ta + v * tc + v * d - 0.5 * a * d * d, v - a * d, -a)
            } else {
                (distance, 0.0, 0.0)
            };
            r.q[j] = from[j] + q;
            r.qd[j] = qd;
            r.qdd[j] = qdd;
        }
        r.phase = if tau < ta || (tau >= ta + tc && tau < 2.0 * ta + tc) {
            Phase::Acceleration
        } else if tau < ta + tc {
            Phase::ConstantVelocity
        } else {
            Phase::Standstill
        };
        r
    }
}

/// The SCARA's work cycle: sixteen seeded pseudo-random waypoints inside the limits (joint 3 between 0.02 and 0.18 m),
/// so that the moves excite every parameter.
pub fn scara_cycle() -> PointToPoint<4> {
    let mut state: u64 = 0x5eed_2024;
    let mut uniform = move || {
        // A 64-bit linear congruential generator (Knuth's MMIX constants): enough for reproducible waypoints.
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let ranges = [[-1.5, 1.5], [-1.5, 1.5], [0.02, 0.18], [-2.0, 2.0]];
    let waypoints =
        (0..16).map(|_| std::array::from_fn(|j| ranges[j][0] + (ranges[j][1] - ranges[j][0]) * uniform())).collect();
    PointToPoint { waypoints, t_acc: 0.3, t_cv: 0.4, t_still: 0.3 }
}

/// Reasonable Slotine–Li gains for the SCARA (joint 3 carries a large armature and viscous friction).
pub fn scara_gains(gamma_inverse: [f64; 15]) -> symdyn_control::SlotineLiGains<4, 15> {
    symdyn_control::SlotineLiGains {
        lambda: [20.0, 20.0, 20.0, 20.0],
        kp: [200.0, 100.0, 4000.0, 20.0],
        kd: [40.0, 20.0, 800.0, 4.0],
        gamma_inverse,
    }
}

/// Relative errors |α̂ − α| / max(|α|, floor) per parameter.
pub fn relative_errors<const B: usize>(estimates: &[f64], truth: &[f64; B], floor: f64) -> [f64; B] {
    std::array::from_fn(|i| (estimates[i] - truth[i]).abs() / truth[i].abs().max(floor))
}
