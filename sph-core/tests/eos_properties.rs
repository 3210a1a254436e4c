//! Contract: every equation of state gives p(rho0) = 0, is strictly
//! increasing in rho (non-decreasing once clamped), and with clamping never
//! returns a negative pressure while leaving positive pressures unchanged.
//! A sign error (`k (rho0 - rho)`) or a Tait B off by gamma fails these.
//! The density diffusion's hydrostatic factor keeps its rest value in
//! tension.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use proptest::prelude::*;
use sph_core::eos::{Eos, EosSpec};

fn specs() -> impl Strategy<Value = EosSpec> {
    prop_oneof![
        (1e-3..1e6f64, any::<bool>()).prop_map(|(stiffness, clamp_negative)| EosSpec::Linear {
            stiffness,
            clamp_negative
        }),
        (1e-2..1e3f64, 1.0..8.0f64, any::<bool>()).prop_map(
            |(sound_speed, gamma, clamp_negative)| {
                EosSpec::Tait {
                    sound_speed,
                    gamma,
                    clamp_negative,
                }
            }
        ),
        (
            1e-2..1e3f64,
            prop::sample::select(vec![1.0, 7.0]),
            any::<bool>()
        )
            .prop_map(|(sound_speed, gamma, clamp_negative)| EosSpec::Tait {
                sound_speed,
                gamma,
                clamp_negative
            }),
    ]
}

fn clamps(spec: &EosSpec) -> bool {
    match spec {
        EosSpec::Linear { clamp_negative, .. } | EosSpec::Tait { clamp_negative, .. } => {
            *clamp_negative
        }
    }
}

proptest! {
    #[test]
    fn rest_density_gives_zero_pressure(spec in specs(), rho0 in 1e-2..1e4f64) {
        let eos = Eos::<f64>::new(&spec, rho0).unwrap();
        prop_assert_eq!(eos.pressure(rho0), 0.0);
        let eos32 = Eos::<f32>::new(&spec, rho0).unwrap();
        prop_assert_eq!(eos32.pressure(rho0 as f32), 0.0);
    }

    #[test]
    fn pressure_is_monotone_in_density(spec in specs(), rho0 in 1e-2..1e4f64, a in 0.5..1.5f64, b in 0.5..1.5f64) {
        prop_assume!((a - b).abs() > 1e-9);
        let eos = Eos::<f64>::new(&spec, rho0).unwrap();
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let (p_lo, p_hi) = (eos.pressure(lo * rho0), eos.pressure(hi * rho0));
        if clamps(&spec) && hi <= 1.0 {
            prop_assert_eq!(p_lo, 0.0);
            prop_assert_eq!(p_hi, 0.0);
        } else {
            prop_assert!(p_lo < p_hi, "{spec:?}: p({lo} rho0) = {p_lo} >= p({hi} rho0) = {p_hi}");
        }
    }

    #[test]
    fn clamping_removes_only_negative_pressure(spec in specs(), rho0 in 1e-2..1e4f64, a in 0.5..1.5f64) {
        let unclamped = match spec {
            EosSpec::Linear { stiffness, .. } => EosSpec::Linear { stiffness, clamp_negative: false },
            EosSpec::Tait { sound_speed, gamma, .. } => EosSpec::Tait { sound_speed, gamma, clamp_negative: false },
        };
        let clamped = match spec {
            EosSpec::Linear { stiffness, .. } => EosSpec::Linear { stiffness, clamp_negative: true },
            EosSpec::Tait { sound_speed, gamma, .. } => EosSpec::Tait { sound_speed, gamma, clamp_negative: true },
        };
        let free = Eos::<f64>::new(&unclamped, rho0).unwrap().pressure(a * rho0);
        let held = Eos::<f64>::new(&clamped, rho0).unwrap().pressure(a * rho0);
        prop_assert_eq!(held, free.max(0.0));
        prop_assert_eq!(free < 0.0, a < 1.0);
    }

    #[test]
    fn the_hydrostatic_factor_is_bounded_by_its_rest_value_in_tension(spec in specs(), rho0 in 1e-2..1e4f64, a in 1e-3..2.0f64) {
        // q = rho drho/dp at max(rho, rho0): its rest value rho0 / c0^2 in
        // tension, where Tait's q ~ rho^(2 - gamma) would grow without
        // bound as a splash thins out; the law's own above rest density.
        let eos = Eos::<f64>::new(&spec, rho0).unwrap();
        let q = eos.hydrostatic_q(a * rho0);
        let rest = rho0 / (eos.sound_speed() * eos.sound_speed());
        if a <= 1.0 {
            prop_assert!((q - rest).abs() <= 1e-12 * rest, "{spec:?}: q({a} rho0) = {q}, rest {rest}");
        } else {
            let own = a * rho0 * eos.drho_dp(a * rho0);
            prop_assert!((q - own).abs() <= 1e-12 * own);
        }
    }

    #[test]
    fn sound_speed_is_the_slope_at_rest(spec in specs(), rho0 in 1e-2..1e4f64) {
        // c^2 = dp/drho at rho0: a central difference, step 1e-6 rho0.
        // (Clamping makes p non-differentiable at rho0, so unclamped only.)
        prop_assume!(!clamps(&spec));
        let eos = Eos::<f64>::new(&spec, rho0).unwrap();
        let d = 1e-6 * rho0;
        let slope = (eos.pressure(rho0 + d) - eos.pressure(rho0 - d)) / (2.0 * d);
        let c2 = eos.sound_speed() * eos.sound_speed();
        prop_assert!((slope - c2).abs() <= 1e-5 * c2, "{spec:?}: slope {slope} vs c^2 {c2}");
    }
}

#[test]
fn bad_parameters_are_rejected_with_their_name() {
    let e = Eos::<f64>::new(
        &EosSpec::Linear {
            stiffness: -1.0,
            clamp_negative: false,
        },
        10.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("stiffness"), "{e}");
    let e = Eos::<f64>::new(
        &EosSpec::Tait {
            sound_speed: 10.0,
            gamma: 0.5,
            clamp_negative: false,
        },
        10.0,
    )
    .unwrap_err();
    assert!(e.to_string().contains("gamma"), "{e}");
}
