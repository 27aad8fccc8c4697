//! The material and gas libraries against physics they must obey: every entry in its
//! physical range, the paper's entries bit for bit, the mean free path against the
//! kinetic-theory closed form, helium against air as the perfect-gas relations say,
//! and silicon's isotropic average against the crystal's directional moduli.
//! (The composite plate of library materials is verified in `plate.rs`.)

use microjet::library::gases::{self, GASES, GasSpec, kinetic_mean_free_path};
use microjet::library::materials::{self, MATERIALS, MaterialSpec, PiezoSpec};
use microjet::model::air::Air;
use microjet::model::device::{CROOK_DIAPHRAGM, CROOK_PZT, PZT5A_D31};

#[test]
fn every_material_lies_in_its_physical_range() {
    for e in MATERIALS {
        let m = MaterialSpec::Named(e.name.into())
            .resolve("diaphragm")
            .unwrap_or_else(|err| panic!("{}: {err}", e.name));
        assert!(m.youngs_modulus > 0.0 && m.density > 0.0, "{}", e.name);
        assert!(
            m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5,
            "{}",
            e.name
        );
        if let Some(p) = e.piezo {
            let (_, q) = PiezoSpec::Named(e.name.into()).resolve().unwrap();
            assert_eq!(p, q);
            assert!(p.relative_permittivity_free >= 1.0, "{}", e.name);
            let clamped = p
                .relative_permittivity_clamped
                .expect("every PZT entry has ε33S");
            assert!(
                clamped >= 1.0 && clamped < p.relative_permittivity_free,
                "{}",
                e.name
            );
            assert!((0.0..1.0).contains(&p.loss_tangent), "{}", e.name);
            // Soft PZTs couple more and lose more than hard ones: |d31| in 100–300 pm/V.
            assert!((100e-12..300e-12).contains(&p.d31), "{}", e.name);
        }
    }
}

#[test]
fn brass_and_pzt5a_are_the_papers_numbers() {
    let brass = MaterialSpec::Named("brass".into())
        .resolve("diaphragm")
        .unwrap();
    assert_eq!(brass, CROOK_DIAPHRAGM);
    let (pzt, piezo) = PiezoSpec::Named("pzt_5a".into()).resolve().unwrap();
    assert_eq!(pzt, CROOK_PZT);
    assert_eq!(piezo.d31.to_bits(), PZT5A_D31.to_bits());
}

#[test]
fn silicon_average_lies_between_the_crystal_bounds() {
    use materials::{SILICON_C11 as C11, SILICON_C12 as C12, SILICON_C44 as C44};
    let si = materials::material("silicon").unwrap().material;
    // Compliances of the cubic crystal; E along <100> is 1/s11, along <110>
    // 1/(s11 − (s11 − s12 − s44/2)/2) (direction cosines l = m = 1/√2).
    let det = (C11 - C12) * (C11 + 2.0 * C12);
    let (s11, s12, s44) = ((C11 + C12) / det, -C12 / det, 1.0 / C44);
    let e100 = 1.0 / s11;
    let e110 = 1.0 / (s11 - 0.5 * (s11 - s12 - 0.5 * s44));
    println!(
        "silicon: E<100> = {:.1} GPa, E<110> = {:.1} GPa, VRH E = {:.2} GPa, ν = {:.4}",
        e100 / 1e9,
        e110 / 1e9,
        si.youngs_modulus / 1e9,
        si.poisson_ratio
    );
    // Hopcroft et al. quote 130 and 169 GPa for the (100) wafer's two directions.
    assert!((e100 / 130e9 - 1.0).abs() < 2e-3, "{e100}");
    assert!((e110 / 169e9 - 1.0).abs() < 2e-3, "{e110}");
    assert!(e100 < si.youngs_modulus && si.youngs_modulus < e110);
    assert!(
        (si.poisson_ratio - 0.223).abs() < 5e-4,
        "{}",
        si.poisson_ratio
    );
}

#[test]
fn air_reproduces_the_paper_bit_for_bit() {
    let gas = GasSpec::Named("air".into()).resolve().unwrap();
    assert_eq!(gas.air, Air::PAPER);
    // T follows from P = ρRT with R = 287.05 J/(kg K): the standard 288.15 K.
    let t = gas.thermo.temperature;
    assert_eq!(t, 101_325.0 / (1.225 * 287.05));
    assert!((t - 288.15).abs() < 5e-3, "{t}");
    // Standard-atmosphere sea-level sound speed 340.294 m/s (U.S. Standard Atmosphere
    // 1976): √(γ P/ρ) with the paper's P and ρ.
    assert!((gas.thermo.sound_speed() / 340.294 - 1.0).abs() < 1e-6);
}

#[test]
fn mean_free_paths_follow_the_kinetic_theory_formula() {
    for e in GASES {
        let g = e.gas();
        let mu = g.air.ambient_density * g.air.kinematic_viscosity;
        let closed = mu / g.air.ambient_pressure
            * (std::f64::consts::PI * g.thermo.specific_gas_constant * g.thermo.temperature / 2.0)
                .sqrt();
        let kinetic = kinetic_mean_free_path(mu, g.air.ambient_pressure, &g.thermo);
        let err = (g.air.mean_free_path - closed).abs() / closed;
        println!(
            "{}: λ = {:.4} µm, kinetic formula {:.4} µm, relative difference {err:.2e}",
            e.name,
            g.air.mean_free_path * 1e6,
            kinetic * 1e6
        );
        // The tabulated gases use the formula (round-off); air keeps the paper's
        // 0.065 µm, which the formula gives as 0.0654 µm.
        let tolerance = if e.name == "air" { 1e-2 } else { 1e-14 };
        assert!(err < tolerance, "{}: {err}", e.name);
    }
}

#[test]
fn helium_against_air_scales_as_a_perfect_gas() {
    let air = gases::gas_entry("air").unwrap().gas();
    let he = gases::gas_entry("helium").unwrap().gas();
    // Sound speed: √(γ_He R_He T_He / (γ_air R_air T_air)) with M_air/M_He = 7.24.
    let c_ratio = he.thermo.sound_speed() / air.thermo.sound_speed();
    // Mean free path ∝ μ√(RT)/P; kinematic viscosity ∝ μ/ρ.
    let lambda_ratio = he.air.mean_free_path / air.air.mean_free_path;
    let nu_ratio = he.air.kinematic_viscosity / air.air.kinematic_viscosity;
    println!("helium/air: c {c_ratio:.4}, λ {lambda_ratio:.4}, ν {nu_ratio:.4}");
    let expected_c = ((5.0_f64 / 3.0) / 1.4 * (28.9644 / 4.002602) * (300.0 / 288.15)).sqrt();
    assert!(
        (c_ratio / expected_c - 1.0).abs() < 1e-4,
        "{c_ratio} vs {expected_c}"
    );
    // Helium's sound speed at 300 K is ≈ 1019 m/s, three times air's.
    assert!((he.thermo.sound_speed() - 1019.0).abs() < 1.0);
    // Light and viscous: λ about 3×, ν about 8× air's.
    assert!((2.8..3.1).contains(&lambda_ratio), "{lambda_ratio}");
    assert!((7.8..8.5).contains(&nu_ratio), "{nu_ratio}");
}

#[test]
fn unknown_names_give_the_list_and_the_nearest() {
    let e = materials::material("pzt5j").unwrap_err().to_string();
    assert!(e.contains("unknown material \"pzt5j\""), "{e}");
    assert!(
        e.contains("\"pzt_5a\"") && e.contains("\"polyimide\""),
        "{e}"
    );
    let e = GasSpec::Named("argon".into())
        .resolve()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown gas \"argon\"") && e.contains("\"helium\""),
        "{e}"
    );
}
