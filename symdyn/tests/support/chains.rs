//! Serial chains of any length with general geometry, written as TOML descriptions the way a user writes them: the
//! scaling tests and benches of the paths that never expand the model.

use std::fmt::Write as _;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A TOML description of an `n`-joint standard-DH chain: every fourth joint prismatic (starting with the third),
/// link lengths, offsets and twists that are not multiples of π/2, offsets in θ, centres of mass off every axis,
/// inertias with products of inertia, and armature, viscous and Coulomb friction on every drive.
pub fn chain_toml(n: usize, seed: u64) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = format!("name = \"chain{n}\"\nconvention = \"standard\"\ngravity = [0.0, 0.0, -9.81]\n\n");
    for j in 0..n {
        let prismatic = j % 4 == 2;
        let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let _ = writeln!(s, "[[joint]]");
        let _ = writeln!(s, "type = \"{}\"", if prismatic { "prismatic" } else { "revolute" });
        let _ = writeln!(s, "a = {:.4}", rng.random_range(0.05..0.3));
        let _ = writeln!(s, "alpha = {:.4}", sign * rng.random_range(0.3..1.3));
        let _ = writeln!(s, "d = {:.4}", rng.random_range(0.02..0.2));
        let _ = writeln!(s, "theta = {:.4}", rng.random_range(-0.5..0.5));
        let range = if prismatic { 0.3 } else { 2.5 };
        let _ = writeln!(s, "position_limits = [{}, {range}]\nvelocity_limit = 1.5\n", -range);
        let _ = writeln!(s, "[joint.link]\nmass = {:.3}", rng.random_range(0.5..3.0));
        let c: [f64; 3] = std::array::from_fn(|_| rng.random_range(-0.1..0.1));
        let _ = writeln!(s, "com = [{:.3}, {:.3}, {:.3}]", c[0], c[1], c[2]);
        // Principal moments from three positive "half" moments satisfy the triangle inequality.
        let h: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.004..0.015));
        let p: [f64; 3] = std::array::from_fn(|_| rng.random_range(-0.001..0.001));
        let _ = writeln!(
            s,
            "inertia = {{ about = \"com\", xx = {:.5}, yy = {:.5}, zz = {:.5}, xy = {:.5}, xz = {:.5}, yz = {:.5} }}\n",
            h[1] + h[2],
            h[0] + h[2],
            h[0] + h[1],
            p[0],
            p[1],
            p[2]
        );
        let _ = writeln!(s, "[joint.drive]\narmature = 0.1\nviscous = 0.2\ncoulomb = 0.3\n");
    }
    s
}
