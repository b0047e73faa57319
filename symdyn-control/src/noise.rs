//! White Gaussian noise for the simulated measurements and the identification's excitation: one standard normal
//! draw from a seeded generator, the same sequence for the same seed on every machine.

use rand::Rng;

/// A standard normal draw (Box–Muller on two uniform draws, the first kept away from 0).
pub fn standard_normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
