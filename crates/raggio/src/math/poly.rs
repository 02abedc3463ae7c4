//! Real roots of polynomials of degree ≤ 4 in an interval, for the torus (RTFGU §19.7).
//!
//! Closed-form quartic formulas (Ferrari) lose many digits when roots are close, so this
//! isolates the roots instead: between consecutive roots of the derivative (found the
//! same way, recursively) a polynomial is monotonic and has at most one root, which a
//! safeguarded Newton iteration finds to full precision inside its sign-change bracket
//! (the approach of Collins and Loos' derivative sequences; see also Press et al.,
//! *Numerical Recipes* §9.4 for Newton with bisection fallback).

use super::gamma;

/// The most coefficients handled: degree 4.
const N: usize = 5;

/// `p(x)` by Horner's rule, with `c[i]` the coefficient of `xⁱ`, and a bound on its
/// rounding error, γ(2n) Σ |cᵢ| |x|ⁱ (Higham, *Accuracy and Stability*, §5.1).
#[inline]
pub fn eval(c: &[f64], x: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut bound = 0.0;
    for &ci in c.iter().rev() {
        p = p * x + ci;
        bound = bound * x.abs() + ci.abs();
    }
    (p, bound * gamma(2 * c.len() as u32))
}

/// The real roots of the polynomial `c` (ascending coefficients, at most 5) in
/// `[lo, hi]`, ascending, written into `out`; returns how many. A root of even
/// multiplicity (a tangent) is reported when the polynomial at a critical point is zero
/// within its rounding error.
pub fn roots_in(c: &[f64], lo: f64, hi: f64, out: &mut [f64; 4]) -> usize {
    // Drop vanishing leading coefficients.
    let mut deg = c.len().min(N);
    while deg > 0 && c[deg - 1] == 0.0 {
        deg -= 1;
    }
    let c = &c[..deg];
    if deg <= 1 || !(lo <= hi) {
        return 0;
    }
    if deg == 2 {
        let x = -c[0] / c[1];
        if x >= lo && x <= hi {
            out[0] = x;
            return 1;
        }
        return 0;
    }
    // Critical points: the roots of the derivative.
    let mut dc = [0.0; N];
    for i in 1..deg {
        dc[i - 1] = c[i] * i as f64;
    }
    let mut crit = [0.0; 4];
    let nc = roots_in(&dc[..deg - 1], lo, hi, &mut crit);
    let mut ends = [0.0; 6];
    ends[0] = lo;
    ends[1..=nc].copy_from_slice(&crit[..nc]);
    ends[nc + 1] = hi;
    let ends = &ends[..nc + 2];
    let mut n = 0;
    let mut push = |x: f64, out: &mut [f64; 4]| {
        if n < 4 && (n == 0 || x > out[n - 1]) {
            out[n] = x;
            n += 1;
        }
    };
    for (k, w) in ends.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let (pa, ea) = eval(c, a);
        let (pb, _) = eval(c, b);
        // A critical point where p vanishes within rounding: a double root (tangency).
        if pa == 0.0 || (k > 0 && pa.abs() <= ea) {
            push(a, out);
            continue;
        }
        if (pa < 0.0) != (pb < 0.0) && pb != 0.0 {
            push(refine(c, a, b, pa), out);
        }
    }
    let (ph, _) = eval(c, hi);
    if ph == 0.0 {
        push(hi, out);
    }
    n
}

/// The root of `c` in the bracket `[a, b]`, where `p(a) = pa` and `p(b)` has the other
/// sign: Newton steps, falling back to bisection whenever a step leaves the bracket.
fn refine(c: &[f64], mut a: f64, mut b: f64, pa: f64) -> f64 {
    let neg_at_a = pa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let (p, _) = eval(c, x);
        if p == 0.0 {
            return x;
        }
        if (p < 0.0) == neg_at_a {
            a = x;
        } else {
            b = x;
        }
        let mut dp = 0.0;
        for (i, &ci) in c.iter().enumerate().skip(1).rev() {
            dp = dp * x + ci * i as f64;
        }
        let newton = x - p / dp;
        let next = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if next == x || !(a < b) || b - a <= f64::EPSILON * a.abs().max(b.abs()) {
            return next.clamp(a, b);
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of Π (x − rᵢ), ascending.
    fn from_roots(r: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &ri in r {
            let mut next = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                next[i + 1] += ci;
                next[i] -= ri * ci;
            }
            c = next;
        }
        c
    }

    #[test]
    fn quartic_with_four_distinct_roots() {
        let want = [-3.0, -0.5, 1.25, 7.0];
        let c = from_roots(&want);
        let mut out = [0.0; 4];
        assert_eq!(roots_in(&c, -10.0, 10.0, &mut out), 4);
        for (g, w) in out.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{g} vs {w}");
        }
        // Only those inside the interval.
        assert_eq!(roots_in(&c, 0.0, 5.0, &mut out), 1);
        assert!((out[0] - 1.25).abs() < 1e-12);
    }

    #[test]
    fn close_roots_are_separated() {
        let want = [1.0, 1.0 + 1e-6, 2.0, 3.0];
        let c = from_roots(&want);
        let mut out = [0.0; 4];
        assert_eq!(roots_in(&c, 0.0, 4.0, &mut out), 4);
        // The pair is ill-conditioned: rounding the coefficients alone (≈ 1e-15 of 50)
        // moves it by ≈ 1e-15·50 / |p'(1)| ≈ 2.5e-8.
        assert!(
            (out[0] - 1.0).abs() < 3e-8 && (out[1] - (1.0 + 1e-6)).abs() < 3e-8,
            "{out:?}"
        );
    }

    #[test]
    fn double_root_is_found_and_no_roots_is_none() {
        let c = from_roots(&[2.0, 2.0, -1.0, 5.0]);
        let mut out = [0.0; 4];
        let n = roots_in(&c, 0.0, 4.0, &mut out);
        assert!(n >= 1 && (out[0] - 2.0).abs() < 1e-7, "{:?}", &out[..n]);
        // x⁴ + 1 has no real roots.
        assert_eq!(roots_in(&[1.0, 0.0, 0.0, 0.0, 1.0], -5.0, 5.0, &mut out), 0);
    }
}
