//! Identification runs of the big arms: the 7-DOF Panda model along an optimized Fourier trajectory (base parameters within 1 % from noise-free data, a
//! payload within 2 %), and the 6-DOF PUMA's reported standard deviations against the spread over seeded noisy
//! repetitions.

#[path = "support/idim.rs"]
mod support;

use generated::{Panda, Puma560};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use symdyn_ident::idim::{
    ExcitationOptions, FrictionTerms, IdentifyOptions, Layout, PayloadOptions, design_excitation, identify,
    identify_payload, simulate,
};
use symdyn_model::RobotModel;

use support::{assert_payload_within, assert_within_one_percent, load, mean_and_spread, with_load};
use symdyn_control::noise::standard_normal;

fn panda_excitation() -> symdyn_ident::idim::FourierTrajectory<7> {
    let options = ExcitationOptions { iterations: 150, seed: 21, ..ExcitationOptions::default() };
    let ex = design_excitation(&Panda, &options).expect("designed");
    assert!(ex.condition_number < ex.initial_condition_number, "the optimizer improves the start");
    ex.trajectory
}

#[test]
fn panda_base_parameters_within_one_percent_from_noise_free_data() {
    let model = Panda;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let offsets = ["FO1", "FO2", "FO3", "FO4", "FO5", "FO6", "FO7"];
    assert_eq!(layout.names[62..], offsets, "the Panda description has no offsets: they are added");
    let truth: Vec<f64> =
        model.nominal_base_parameters().iter().copied().chain([0.2, -0.3, 0.1, 0.25, -0.05, 0.08, 0.03]).collect();
    let record = simulate(&model, &layout, &truth, &panda_excitation(), 500.0).expect("simulated");
    let id = identify(&model, &record, None, &IdentifyOptions::default()).expect("identified");
    assert_within_one_percent(&id.estimate.names, &id.estimate.values, &truth);
    let held_out = id.validation.as_ref().expect("held out").relative_error_percent;
    assert!(held_out < 0.05, "held-out relative error {held_out} %");
}

#[test]
fn puma_standard_deviations_match_the_spread_over_noisy_repetitions() {
    let model = Puma560;
    let options = ExcitationOptions { iterations: 100, seed: 5, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("designed").trajectory;
    let layout = Layout::new(&model, &FrictionTerms::default());
    let truth = model.nominal_base_parameters().to_vec();
    let clean = simulate(&model, &layout, &truth, &trajectory, 500.0).expect("simulated");
    // Different noise per joint, so that the weighting matters.
    let noise = [0.8, 1.2, 0.6, 0.05, 0.04, 0.03];
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let reps = 40;
    let p = layout.len();
    let mut values = Vec::new();
    let mut variances = vec![0.0; p];
    let id_options = IdentifyOptions { estimation_fraction: None, ..IdentifyOptions::default() };
    for _ in 0..reps {
        let mut record = clean.clone();
        for (j, tau) in record.tau.iter_mut().enumerate() {
            tau.iter_mut().for_each(|v| *v += noise[j] * standard_normal(&mut rng));
        }
        let id = identify(&model, &record, None, &id_options).expect("identified");
        for (v, s) in variances.iter_mut().zip(&id.estimate.std) {
            *v += s * s / reps as f64;
        }
        values.push(id.estimate.values);
    }
    let mut ratios = Vec::new();
    for (i, (name, variance)) in layout.names.iter().zip(&variances).enumerate() {
        let (_, spread) = mean_and_spread(&values, i);
        let reported = variance.sqrt();
        let ratio = spread / reported;
        assert!(
            (0.6..1.6).contains(&ratio),
            "{name}: empirical spread {spread:.4e} over {reps} runs, reported {reported:.4e} (ratio {ratio:.3})"
        );
        ratios.push(ratio);
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios[p / 2];
    assert!((0.85..1.2).contains(&median), "median ratio of spread to reported std {median:.3}");
}

#[test]
fn a_panda_payload_is_recovered_within_two_percent() {
    let model = Panda;
    let (m, c, i_c) = (1.2, [0.01, -0.02, 0.09], [0.004, 0.005, 0.003]);
    let beta = with_load(&model, &load(m, c, i_c));
    let layout = Layout::new(&model, &FrictionTerms::none());
    let record = simulate(&model, &layout, &beta, &panda_excitation(), 500.0).expect("simulated");
    let id = identify_payload(&model, &record, None, &PayloadOptions::default()).expect("identified");
    assert_payload_within(&id.payload, m, c, i_c, 0.02);
}
