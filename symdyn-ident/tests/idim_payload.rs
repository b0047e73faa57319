//! Payload identification on a known robot: mass, centre of mass and inertia of a load on the last link recovered
//! from simulated data, and the identifiable subset for a robot that cannot see all ten parameters.

use generated::{Puma5603Dof, Scara};
use symdyn_ident::idim::payload::PAYLOAD_PARAMETERS;
use symdyn_ident::idim::{
    ExcitationOptions, FrictionTerms, Layout, PayloadOptions, design_excitation, identify_payload, simulate,
};

#[path = "support/idim.rs"]
mod support;
use support::{assert_payload_within, load, with_load};

#[test]
fn a_load_on_the_puma_3dof_is_recovered_within_two_percent() {
    let model = Puma5603Dof;
    let (m, c, i_c) = (2.5, [0.04, -0.03, 0.06], [0.012, 0.015, 0.009]);
    let beta = with_load(&model, &load(m, c, i_c));
    let options = ExcitationOptions { iterations: 60, seed: 4, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("designed").trajectory;
    let layout = Layout::new(&model, &FrictionTerms::none());
    let record = simulate(&model, &layout, &beta, &trajectory, 200.0).expect("simulated");
    let id = identify_payload(&model, &record, None, &PayloadOptions::default()).expect("identified");
    let p = &id.payload;
    assert_eq!(p.link, 3);
    assert_payload_within(p, m, c, i_c, 0.02);
    let (_, com_std) = p.com.expect("centre of mass");
    for a in 0..3 {
        assert!(com_std[a] > 0.0 && com_std[a] < 0.01 * c[a].abs(), "COM[{a}] std {}", com_std[a]);
    }
    let inertia = p.inertia_com.expect("inertia about the centre of mass");
    for (a, row) in inertia.iter().enumerate() {
        for (b, value) in row.iter().enumerate().filter(|(b, _)| *b != a) {
            assert!(value.abs() <= 0.02 * i_c[0], "I_c[{a}][{b}]: got {value}, want 0");
        }
    }
    let held_out = id.validation.as_ref().expect("held out");
    assert!(held_out.relative_error_percent < 0.05, "held-out error {} %", held_out.relative_error_percent);
}

#[test]
fn a_scara_sees_only_the_mass_first_moments_and_zz_of_its_load() {
    let model = Scara;
    let extra = load(1.5, [0.02, 0.03, 0.05], [0.004, 0.005, 0.006]);
    let beta = with_load(&model, &extra);
    let friction = FrictionTerms { offset: false, ..FrictionTerms::default() };
    let options = ExcitationOptions::<4> { iterations: 30, seed: 2, friction, ..ExcitationOptions::default() };
    let trajectory = design_excitation(&model, &options).expect("designed").trajectory;
    let layout = Layout::new(&model, &FrictionTerms::none());
    let record = simulate(&model, &layout, &beta, &trajectory, 200.0).expect("simulated");
    let id = identify_payload(&model, &record, None, &PayloadOptions::default()).expect("identified");
    let p = &id.payload;
    let seen: Vec<&str> =
        PAYLOAD_PARAMETERS.iter().zip(&p.identifiable).filter(|(_, b)| **b).map(|(n, _)| *n).collect();
    assert_eq!(seen, ["ZZ", "MX", "MY", "M"], "identifiable load parameters of the SCARA");
    for name in ["ZZ", "MX", "MY", "M"] {
        let i = PAYLOAD_PARAMETERS.iter().position(|n| *n == name).expect("a name");
        let (got, _) = p.value(name).expect("identifiable");
        assert!((got - extra[i]).abs() <= 0.02 * extra[i].abs(), "{name}: got {got}, want {}", extra[i]);
    }
    assert!(p.com.is_none() && p.inertia_com.is_none(), "MZ and the tilting inertias are not seen");
    assert!(p.value("XX").is_none(), "XX is not identifiable");
}
