//! The synthetic campaigns: UR5, Puma 560 and Panda with the true table perturbed by up to
//! 1 mm and 0.1° (base 2 mm and 0.05°, tool point 3 mm), 1000 configurations within the limits, a
//! 70/30 train/test split. The calibrated chain is judged on the test configurations against the true
//! arm's own FK (kin-core's `Chain::fk`, not the calibration model).

use kin_calib::synthetic::{Perturbation, configurations, measure, perturb};
use kin_calib::{Calibration, Options, calibrate};
use kin_core::Chain;

struct Campaign<const N: usize> {
    truth: Chain<f64, N>,
    fit: Calibration<N>,
    /// RMS and max of the calibrated chain's test positions against the true arm's.
    test_rms: f64,
    test_max: f64,
}

fn campaign<const N: usize>(nominal: &Chain<f64, N>, sigma: f64, seed: u64) -> Campaign<N> {
    campaign_with(nominal, sigma, seed, &Options::default())
}

fn campaign_with<const N: usize>(nominal: &Chain<f64, N>, sigma: f64, seed: u64, options: &Options) -> Campaign<N> {
    let truth = perturb(nominal, &Perturbation::default(), seed);
    let qs = configurations(nominal, 1000, seed + 1);
    let (train, test) = qs.split_at(700);
    let measured = measure(&truth, train, sigma, seed + 2);
    let exact_test = measure(&truth, test, 0.0, 0);
    let fit = calibrate(nominal, &measured, options).expect("calibrates");
    let r = fit.evaluate(&exact_test);
    Campaign { truth, fit, test_rms: r.rms, test_max: r.max }
}

fn largest_length<const N: usize>(chain: &Chain<f64, N>) -> f64 {
    chain.joints().iter().map(|j| j.a().abs().max(j.d().abs())).fold(0.0, f64::max)
}

fn show<const N: usize>(name: &str, c: &Campaign<N>) {
    println!(
        "{name}: before {:.3} mm rms; train after {:.3e} m (model {:.3e}); test {:.3e} m rms, {:.3e} max; iterations {}; cond {:.2e}; largest |a|,|d| {:.4} m",
        c.fit.before().rms * 1e3,
        c.fit.after().rms,
        c.fit.model_after().rms,
        c.test_rms,
        c.test_max,
        c.fit.iterations(),
        c.fit.condition_number(),
        largest_length(c.fit.chain()),
    );
    println!("{}", c.fit.report());
    println!("true table's largest |a|, |d|: {:.4} m", largest_length(&c.truth));
}

/// Noise-free: within 1e-9 m RMS of the true arm on the test configurations, and no length past a
/// metre in the calibrated chain or the model.
fn check_noise_free<const N: usize>(name: &str, nominal: &Chain<f64, N>, seed: u64) {
    let c = campaign(nominal, 0.0, seed);
    show(name, &c);
    assert!(c.test_rms < 1e-9, "{name}: test rms {}", c.test_rms);
    assert!(c.fit.after().rms < 1e-9, "{name}: train rms {}", c.fit.after().rms);
    assert_small(name, &c);
}

/// No fitted length past a metre; and the calibrated chain's FK is the fitted model's.
fn assert_small<const N: usize>(name: &str, c: &Campaign<N>) {
    for p in c.fit.free() {
        if p.is_length() {
            assert!((c.fit.value(*p)).abs() < 1.0, "{name}: {p} = {}", c.fit.value(*p));
        }
    }
    for q in configurations(c.fit.nominal(), 50, 99) {
        let (a, b) = (c.fit.chain().fk(&q), c.fit.model_fk(&q));
        assert!((a.translation.vector - b.translation.vector).norm() < 1e-10, "{name}: chain and model differ");
        assert!(a.rotation.angle_to(&b.rotation) < 1e-10, "{name}: chain and model differ");
    }
}

/// 0.05 mm Gaussian noise per axis on the training measurements (0.087 mm RMS): within 0.02 mm RMS of
/// the true arm's positions on the test configurations.
fn check_noisy<const N: usize>(name: &str, nominal: &Chain<f64, N>, seed: u64) {
    let c = campaign(nominal, 0.05e-3, seed);
    show(name, &c);
    assert!(c.test_rms < 0.02e-3, "{name}: test rms {}", c.test_rms);
    // The training residual is the noise's size: the fit neither misses the arm nor fits the noise.
    let after = c.fit.after().rms;
    assert!(after > 0.07e-3 && after < 0.1e-3, "{name}: train rms {after}");
    assert_small(name, &c);
    // Hayati's twists the noise alone made are dismissed, so the chain itself stays small too.
    assert!(largest_length(c.fit.chain()) < 1.0, "{name}: the chain has a length past a metre");
}

#[test]
fn ur5_exact_and_noisy() {
    check_noise_free("ur5", &kin_robots::ur5::<f64>(), 20);
    check_noisy("ur5", &kin_robots::ur5::<f64>(), 30);
}

#[test]
fn puma560_exact_and_noisy() {
    check_noise_free("puma560", &kin_robots::puma560::<f64>(), 40);
    check_noisy("puma560", &kin_robots::puma560::<f64>(), 50);
}

#[test]
fn panda_exact_and_noisy() {
    check_noise_free("panda", &kin_robots::panda::<f64>(), 60);
    check_noisy("panda", &kin_robots::panda::<f64>(), 70);
}

/// A UR5 whose parallel axes are also tilted sideways by up to 0.05° (as real ones are: UR's factory
/// tables then carry d values of hundreds of metres). With Hayati's twist the fitted parameters stay
/// small and the fit is exact; plain modified DH cannot reach that arm with small parameters.
#[test]
fn ur5_with_tilted_parallel_axes() {
    let nominal = kin_robots::ur5::<f64>();
    let truth = kin_calib::synthetic::tilted(&nominal, &Perturbation::default(), 0.05f64.to_radians(), 80);
    println!("true table's largest |a|, |d|: {:.1} m", largest_length(&truth));
    let qs = configurations(&nominal, 1000, 81);
    let (train, test) = qs.split_at(700);
    let test = measure(&truth, test, 0.0, 0);
    for (sigma, bound) in [(0.0, 1e-9), (0.05e-3, 0.02e-3)] {
        let m = measure(&truth, train, sigma, 82);
        let fit = calibrate(&nominal, &m, &Options::default()).unwrap();
        let c = Campaign {
            truth: truth.clone(),
            test_rms: fit.evaluate(&test).rms,
            test_max: fit.evaluate(&test).max,
            fit,
        };
        show("ur5 tilted, hayati", &c);
        assert!(c.test_rms < bound, "hayati, noise {sigma}: test rms {}", c.test_rms);
        assert_small("ur5 tilted", &c);
        // The tilts are found (not dismissed as noise), and the condition number stays modest.
        assert!(
            c.fit.free().contains(&kin_calib::Parameter::Beta(2))
                && c.fit.free().contains(&kin_calib::Parameter::Beta(3))
        );
        assert!(c.fit.condition_number() < 1e3);
        let plain = Options { parallel_tolerance: 0.0, ..Options::default() };
        let fit = calibrate(&nominal, &m, &plain).unwrap();
        let c = Campaign {
            truth: truth.clone(),
            test_rms: fit.evaluate(&test).rms,
            test_max: fit.evaluate(&test).max,
            fit,
        };
        show("ur5 tilted, plain mdh", &c);
        // The trap: without Hayati's twist, lengths run far past a metre and the conditioning is poor.
        let largest = c.fit.free().iter().filter(|p| p.is_length()).map(|&p| c.fit.value(p).abs()).fold(0.0, f64::max);
        assert!(largest > 10.0 && c.fit.condition_number() > 1e5, "plain: {largest} m, {}", c.fit.condition_number());
    }
}

mod laws {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(6))]

        /// Any arm within the perturbation of the nominal UR5 or Puma is recovered from exact
        /// measurements: positions at fresh configurations agree to 1e-9 m.
        #[test]
        fn exact_measurements_recover_the_arm(seed in any::<u64>(), puma in any::<bool>()) {
            let nominal = if puma { kin_robots::puma560::<f64>() } else { kin_robots::ur5::<f64>() };
            let truth = perturb(&nominal, &Perturbation::default(), seed);
            let qs = configurations(&nominal, 150, seed ^ 1);
            let fit = calibrate(&nominal, &measure(&truth, &qs[..100], 0.0, 0), &Options::default()).unwrap();
            let test = fit.evaluate(&measure(&truth, &qs[100..], 0.0, 0));
            prop_assert!(test.rms < 1e-9, "test rms {}", test.rms);
        }

        /// Calibrating the nominal arm's own exact measurements changes nothing.
        #[test]
        fn the_nominal_is_a_fixed_point(seed in any::<u64>()) {
            let nominal = kin_robots::panda::<f64>();
            let qs = configurations(&nominal, 60, seed);
            let fit = calibrate(&nominal, &measure(&nominal, &qs, 0.0, 0), &Options::default()).unwrap();
            for (p, change) in fit.changes() {
                prop_assert!(change.abs() < 1e-12, "{p} moved by {change}");
            }
        }
    }
}
