//! Gauss–Legendre quadrature along the span.

/// Abscissae on [0, 1] and weights (summing to 1) of the 4-point Gauss–Legendre
/// rule, exact for polynomials up to degree 7: every element integrand here is at
/// most degree 7 on a stretch where the section properties are linear.
pub const GAUSS4: [(f64, f64); 4] = {
    const A: f64 = 0.339_981_043_584_856_3;
    const B: f64 = 0.861_136_311_594_052_6;
    const WA: f64 = 0.652_145_154_862_546_1;
    const WB: f64 = 0.347_854_845_137_453_9;
    [
        (0.5 * (1.0 - B), 0.5 * WB),
        (0.5 * (1.0 - A), 0.5 * WA),
        (0.5 * (1.0 + A), 0.5 * WA),
        (0.5 * (1.0 + B), 0.5 * WB),
    ]
};

/// Quadrature points (r, weight) on [r0, r1], split at every property station
/// strictly inside, so that the piecewise-linear properties are polynomial on each
/// piece and the 4-point rule is exact there.
pub fn span_points(r0: f64, r1: f64, stations: &[f64]) -> Vec<(f64, f64)> {
    let mut cuts = Vec::with_capacity(4);
    cuts.push(r0);
    let eps = 1e-12 * (r1 - r0);
    cuts.extend(
        stations
            .iter()
            .copied()
            .filter(|&s| s > r0 + eps && s < r1 - eps),
    );
    cuts.push(r1);
    let mut pts = Vec::with_capacity(4 * (cuts.len() - 1));
    for c in cuts.windows(2) {
        let h = c[1] - c[0];
        pts.extend(GAUSS4.iter().map(|&(x, w)| (c[0] + x * h, w * h)));
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_point_rule_is_exact_to_degree_seven_and_not_eight() {
        let q = |p: i32| GAUSS4.iter().map(|&(x, w)| w * x.powi(p)).sum::<f64>();
        for p in 0..=7 {
            assert!((q(p) - 1.0 / f64::from(p + 1)).abs() < 1e-15, "degree {p}");
        }
        assert!((q(8) - 1.0 / 9.0).abs() > 1e-6);
    }

    #[test]
    fn span_points_split_at_interior_stations() {
        let pts = span_points(0.4, 0.8, &[0.0, 0.5, 0.75, 1.0]);
        assert_eq!(pts.len(), 12);
        let total: f64 = pts.iter().map(|p| p.1).sum();
        assert!((total - 0.4).abs() < 1e-15);
        // |r - 0.5| has a kink at 0.5: integrated exactly only because of the split.
        let i: f64 = pts.iter().map(|&(r, w)| w * (r - 0.5).abs()).sum();
        assert!((i - (0.5 * 0.01 + 0.5 * 0.09)).abs() < 1e-15);
    }
}
