//! Tests of the twisted tridiagonal solver: dense elimination and the Thomas algorithm as
//! references, the adjoint against the transposed solve, long systems through the
//! continuant's restarts, and non-finite values (never a panic) from a zero pivot.

use super::*;

/// (lower, diag, upper, rhs) of row j, natural order.
type Row = (f64, f64, f64, f64);

/// Dense Gaussian elimination with partial pivoting, the reference.
fn dense_solve(rows: &[Row]) -> Vec<f64> {
    let m = rows.len();
    let mut a = vec![vec![0.0; m + 1]; m];
    for (j, &(lower, diag, upper, rhs)) in rows.iter().enumerate() {
        a[j][j] = diag;
        if j > 0 {
            a[j][j - 1] = lower;
        }
        if j + 1 < m {
            a[j][j + 1] = upper;
        }
        a[j][m] = rhs;
    }
    for c in 0..m {
        let p = (c..m)
            .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
            .unwrap();
        a.swap(c, p);
        for r in c + 1..m {
            let f = a[r][c] / a[c][c];
            for cc in c..=m {
                a[r][cc] -= f * a[c][cc];
            }
        }
    }
    let mut x = vec![0.0; m];
    for r in (0..m).rev() {
        let s: f64 = (r + 1..m).map(|c| a[r][c] * x[c]).sum();
        x[r] = (a[r][m] - s) / a[r][r];
    }
    x
}

fn rows(m: usize, rhs: impl Fn(f64) -> f64) -> Vec<Row> {
    (0..m)
        .map(|j| {
            let f = j as f64;
            let lower = if j > 0 {
                -0.7 - 0.1 * (0.3 * f).sin()
            } else {
                0.0
            };
            let upper = if j + 1 < m {
                -0.9 + 0.05 * (0.7 * f).cos()
            } else {
                0.0
            };
            (lower, 2.5 + 0.2 * (1.1 * f).sin(), upper, rhs(f))
        })
        .collect()
}

/// The pair rows of a natural-order system (padding rows where the layout has them).
fn pair_rows(layout: &PairLayout, rows: &[Row], p: usize) -> PairRows {
    let (top, bottom) = layout.rows_of(p);
    // Top lane: towards the end is "lower", towards the middle "upper"; bottom lane
    // the other way round.
    let lane = |j: Option<usize>, downwards: bool| match j {
        None => (0.0, 1.0, 0.0, 0.0),
        Some(j) => {
            let (l, d, u, b) = rows[j];
            if downwards {
                (l, d, u, b)
            } else {
                (u, d, l, b)
            }
        }
    };
    let (te0, d0, tm0, b0) = lane(top, true);
    let (te1, d1, tm1, b1) = lane(Some(bottom), false);
    let previous = |q: usize| {
        let (top, bottom) = layout.rows_of(q);
        let t = top.map_or(0.0, |j| rows[j].2);
        (t, rows[bottom].0)
    };
    let coupling = if p == 0 {
        Lanes::default()
    } else {
        let (t, b) = previous(p - 1);
        Lanes::new(te0 * t, te1 * b)
    };
    PairRows {
        toward_end: Lanes::new(te0, te1),
        diag: Lanes::new(d0, d1),
        toward_middle: Lanes::new(tm0, tm1),
        coupling,
        rhs: Lanes::new(b0, b1),
        weight: Lanes::default(),
    }
}

fn solve(t: &mut Twisted, rows: &[Row], factor: bool) -> Vec<f64> {
    let layout = t.layout();
    let k = layout.middle;
    let (above, diag, below, rhs) = rows[k];
    let middle = MiddleRow {
        above,
        diag,
        below,
        rhs,
        weight: 0.0,
    };
    let mut x = vec![Lanes::default(); layout.pairs];
    let x_mid = if factor {
        let pairs = (0..layout.pairs).map(|p| pair_rows(&layout, rows, p));
        t.factor_eliminate(&mut x, pairs, middle)
    } else {
        for (p, x) in x.iter_mut().enumerate() {
            *x = pair_rows(&layout, rows, p).rhs;
        }
        t.eliminate(&mut x, rhs)
    };
    let mut out = vec![f64::NAN; rows.len()];
    out[k] = x_mid;
    let mut visited = vec![false; layout.pairs];
    t.substitute(&mut x, x_mid, |p, v| {
        visited[p] = true;
        let (top, bottom) = layout.rows_of(p);
        if let Some(j) = top {
            out[j] = v.top();
        } else {
            assert_eq!(v.top(), 0.0, "the padding row stays zero");
        }
        out[bottom] = v.bottom();
    });
    assert!(visited.iter().all(|&v| v));
    out
}

#[test]
fn both_right_hand_sides_match_dense_elimination_for_every_size() {
    for m in 1..=12 {
        let first = rows(m, |f| (0.9 * f).cos() + 0.3);
        let second = rows(m, |f| (0.4 * f).sin() - 0.5);
        let mut t = Twisted::new(m);
        let x = solve(&mut t, &first, true);
        let x2 = solve(&mut t, &second, false);
        for (j, (a, b)) in dense_solve(&first)
            .iter()
            .zip(dense_solve(&second))
            .enumerate()
        {
            assert!(
                (x[j] - a).abs() < 1e-14,
                "m = {m}, row {j}: {} vs {a}",
                x[j]
            );
            assert!(
                (x2[j] - b).abs() < 1e-14,
                "m = {m}, row {j}: {} vs {b}",
                x2[j]
            );
        }
    }
}

/// The long systems the look-ahead tests run besides every size up to 40 rows (every pair
/// count up to 20, even and odd): long enough for the orifice to use the look-ahead.
const LOOK_AHEAD_SIZES: [usize; 4] = [61, 99, 160, 641];

/// A factored m-row system and a second right-hand side in pair layout with its middle
/// row's, for the look-ahead tests.
fn factored_with_second_rhs(m: usize) -> (Twisted, Vec<Lanes>, f64) {
    let first = rows(m, |f| (0.9 * f).cos() + 0.3);
    let second = rows(m, |f| (0.4 * f).sin() - 0.5);
    let mut t = Twisted::new(m);
    solve(&mut t, &first, true);
    let layout = t.layout();
    let rhs = (0..layout.pairs)
        .map(|p| pair_rows(&layout, &second, p).rhs)
        .collect();
    (t, rhs, second[layout.middle].3)
}

/// The look-ahead elimination (two pairs per link of its chain) gives the plain one's
/// eliminated right-hand side to round-off, for even and odd pair counts and for systems
/// long enough for the orifice to use it.
#[test]
fn the_look_ahead_elimination_matches_the_plain_one() {
    for m in (1..=40).chain(LOOK_AHEAD_SIZES) {
        let (t, mut plain, middle_rhs) = factored_with_second_rhs(m);
        let mut ahead = plain.clone();
        let (x_plain, x_ahead) = (
            t.eliminate(&mut plain, middle_rhs),
            t.eliminate_lookahead(&mut ahead, middle_rhs),
        );
        let scale = plain
            .iter()
            .flat_map(|x| x.to_array())
            .fold(x_plain.abs(), |s, x| s.max(x.abs()));
        assert!(
            (x_plain - x_ahead).abs() <= 1e-14 * scale,
            "m = {m}: middle"
        );
        for (p, (a, b)) in plain.iter().zip(&ahead).enumerate() {
            for (a, b) in a.to_array().into_iter().zip(b.to_array()) {
                assert!(
                    (a - b).abs() <= 1e-14 * scale,
                    "m = {m}, pair {p}: {a} vs {b}"
                );
            }
        }
    }
}

/// [`Twisted::substitute_lookahead`] gives [`Twisted::substitute`]'s solution to round-off
/// and visits every pair once, with the value it stores.
#[test]
fn the_look_ahead_substitution_matches_the_plain_one() {
    for m in (1..=40).chain(LOOK_AHEAD_SIZES) {
        let (t, mut plain, middle_rhs) = factored_with_second_rhs(m);
        let layout = t.layout();
        let x_middle = t.eliminate(&mut plain, middle_rhs);
        let mut ahead = plain.clone();
        let (mut seen_plain, mut seen_ahead) = (vec![None; layout.pairs], vec![None; layout.pairs]);
        t.substitute(&mut plain, x_middle, |p, x| {
            seen_plain[p] = Some(x.to_array())
        });
        t.substitute_lookahead(&mut ahead, x_middle, |p, x| {
            assert!(seen_ahead[p].is_none(), "m = {m}: pair {p} visited twice");
            seen_ahead[p] = Some(x.to_array());
        });
        let scale = plain
            .iter()
            .flat_map(|x| x.to_array())
            .fold(x_middle.abs(), |s, x| s.max(x.abs()));
        for (p, (a, b)) in plain.iter().zip(&ahead).enumerate() {
            let visited = seen_ahead[p].expect("every pair visited");
            assert_eq!(
                visited,
                b.to_array(),
                "m = {m}, pair {p}: the visit sees the value"
            );
            let plain_pair = a
                .to_array()
                .into_iter()
                .zip(seen_plain[p].expect("visited"));
            for ((a, a_seen), b) in plain_pair.zip(b.to_array()) {
                assert_eq!(a, a_seen);
                assert!(
                    (a - b).abs() <= 1e-14 * scale,
                    "m = {m}, pair {p}: {a} vs {b}"
                );
            }
        }
    }
}

/// The Thomas algorithm in natural order, with the pivots as the continued fraction
/// d_j = b_j − a_j·c_{j−1}/d_{j−1}: the reference for long systems.
fn thomas(rows: &[Row]) -> Vec<f64> {
    let m = rows.len();
    let (mut upper, mut y) = (vec![0.0; m], vec![0.0; m]);
    for (j, &(a, b, c, r)) in rows.iter().enumerate() {
        let (u_prev, y_prev) = if j > 0 {
            (upper[j - 1], y[j - 1])
        } else {
            (0.0, 0.0)
        };
        let d = b - a * u_prev;
        upper[j] = c / d;
        y[j] = (r - a * y_prev) / d;
    }
    for j in (0..m.saturating_sub(1)).rev() {
        y[j] -= upper[j] * y[j + 1];
    }
    y
}

/// Long systems run the continuant through many restarts ([`CONTINUANT_RUN`]); with
/// the diagonal at the orifice's scale (10⁵, so θ grows by 10⁴⁰ per run) they agree
/// with the continued fraction's Thomas solve to round-off.
#[test]
fn long_systems_match_the_thomas_algorithm_through_the_continuant_restarts() {
    for (m, scale) in [
        (15, 1.0),
        (16, 1.0),
        (17, 1.0),
        (34, 1.0),
        (201, 1e5),
        (20_001, 1e5),
    ] {
        let scaled: Vec<Row> = rows(m, |f| (0.37 * f).sin() + 0.2)
            .into_iter()
            .map(|(a, b, c, r)| (scale * a, scale * b, scale * c, r))
            .collect();
        let mut t = Twisted::new(m);
        let x = solve(&mut t, &scaled, true);
        let reference = thomas(&scaled);
        let size = reference.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        for (j, (x, y)) in x.iter().zip(&reference).enumerate() {
            assert!(
                (x - y).abs() <= 1e-13 * size,
                "m = {m}, row {j}: {x} vs Thomas {y}"
            );
        }
    }
}

/// The transposed system's rows: row j of Aᵀ has A's upper entry of row j−1 below the
/// diagonal and A's lower entry of row j+1 above it.
fn transposed(rows: &[Row], rhs: &[f64]) -> Vec<Row> {
    let m = rows.len();
    (0..m)
        .map(|j| {
            let lower = if j > 0 { rows[j - 1].2 } else { 0.0 };
            let upper = if j + 1 < m { rows[j + 1].0 } else { 0.0 };
            (lower, rows[j].1, upper, rhs[j])
        })
        .collect()
}

#[test]
fn the_adjoint_is_the_transposed_solve_and_gives_the_functional() {
    for m in 1..=12 {
        let a = rows(m, |f| (0.9 * f).cos() + 0.3);
        let g = rows(m, |f| (0.4 * f).sin() - 0.5);
        let w: Vec<f64> = (0..m).map(|j| 0.2 + 0.1 * (1.3 * j as f64).cos()).collect();
        let layout = PairLayout::new(m);
        let k = layout.middle;
        let mut t = Twisted::new(m);
        let mut x = vec![Lanes::default(); layout.pairs];
        let pairs = (0..layout.pairs).map(|p| {
            let (top, bottom) = layout.rows_of(p);
            PairRows {
                weight: Lanes::new(top.map_or(0.0, |j| w[j]), w[bottom]),
                ..pair_rows(&layout, &a, p)
            }
        });
        let middle = MiddleRow {
            above: a[k].0,
            diag: a[k].1,
            below: a[k].2,
            rhs: a[k].3,
            weight: w[k],
        };
        let (x_mid, z_mid) = t.factor_eliminate_adjoint(&mut x, pairs, middle);
        let mut z = vec![f64::NAN; m];
        z[k] = z_mid;
        t.substitute_adjoint(&mut x, x_mid, |p, _, zp| {
            let (top, bottom) = layout.rows_of(p);
            if let Some(j) = top {
                z[j] = zp.top();
            }
            z[bottom] = zp.bottom();
        });
        let exact = dense_solve(&transposed(&a, &w));
        for j in 0..m {
            assert!(
                (z[j] - exact[j]).abs() < 1e-14,
                "m = {m}, row {j}: {} vs {}",
                z[j],
                exact[j]
            );
        }
        // zᵀg against wᵀA⁻¹g for a second right-hand side.
        let direct: f64 = dense_solve(&g).iter().zip(&w).map(|(x, w)| x * w).sum();
        let adjoint: f64 = z.iter().zip(&g).map(|(z, row)| z * row.3).sum();
        assert!(
            (direct - adjoint).abs() < 1e-14,
            "m = {m}: {direct} vs {adjoint}"
        );
    }
}

#[test]
fn every_row_has_one_place() {
    for m in 1..=9 {
        let layout = PairLayout::new(m);
        let mut seen = vec![0; m];
        seen[layout.middle] += 1;
        for p in 0..layout.pairs {
            let (top, bottom) = layout.rows_of(p);
            if let Some(j) = top {
                seen[j] += 1;
                assert!(j < layout.middle);
            }
            seen[bottom] += 1;
            assert!(bottom > layout.middle);
        }
        assert!(seen.iter().all(|&n| n == 1), "m = {m}: {seen:?}");
    }
}

#[test]
fn a_zero_pivot_gives_non_finite_values_not_a_panic() {
    let mut t = Twisted::new(3);
    let zero = vec![(0.0, 0.0, 0.0, 1.0); 3];
    let x = solve(&mut t, &zero, true);
    assert!(x.iter().any(|v| !v.is_finite()));
}
