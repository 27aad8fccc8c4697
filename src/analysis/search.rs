//! One-dimensional searches used by the studies: golden-section maximisation,
//! bisection of a sign change, and bracketing a grid maximum.

/// Maximises a unimodal `f` on [a, b] by golden-section search to an interval of
/// width `tol`. Returns (x, f(x)). Errors of `f` are passed through.
pub fn golden_max<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    b: f64,
    tol: f64,
) -> Result<(f64, f64), E> {
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let mut fc = f(c)?;
    let mut fd = f(d)?;
    while (b - a) > tol {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv_phi * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv_phi * (b - a);
            fd = f(d)?;
        }
    }
    Ok(if fc > fd { (c, fc) } else { (d, fd) })
}

/// Index of the largest finite value and the bracket [x_{i−1}, x_{i+1}] around it
/// (clamped at the ends). None if no value is finite.
pub fn bracket_max(xs: &[f64], ys: &[f64]) -> Option<(usize, f64, f64)> {
    let i = ys
        .iter()
        .enumerate()
        .filter(|(_, y)| y.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?
        .0;
    let lo = xs[i.saturating_sub(1)];
    let hi = xs[(i + 1).min(xs.len() - 1)];
    Some((i, lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_peak() {
        let (x, y) =
            golden_max(|x| Ok::<_, ()>(-(x - 1.3f64).powi(2) + 2.0), 0.0, 3.0, 1e-6).unwrap();
        assert!((x - 1.3).abs() < 1e-5 && (y - 2.0).abs() < 1e-10);
    }

    #[test]
    fn bracket_max_skips_nan_and_clamps() {
        let xs = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(
            bracket_max(&xs, &[f64::NAN, 1.0, 0.5, 5.0]),
            Some((3, 2.0, 3.0))
        );
        assert_eq!(bracket_max(&xs, &[f64::NAN; 4]), None);
    }
}
