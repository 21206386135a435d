//! The standard normal CDF, for likelihood of superiority, from statrs' `erfc` (statrs without
//! its default features, so no nalgebra or second rand).

use statrs::function::erf::erfc;

/// `P(Z <= z)` for a standard normal `Z`.
pub(crate) fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

#[cfg(test)]
mod tests {
    use super::normal_cdf;

    #[test]
    fn matches_published_normal_table_values() {
        // Standard normal table values (e.g. Abramowitz & Stegun, table 26.1).
        let cases = [
            (0.0, 0.5),
            (1.0, 0.841_344_746_068_543),
            (1.96, 0.975_002_104_851_780),
            (-1.0, 0.158_655_253_931_457),
            (2.5, 0.993_790_334_674_224),
            (-3.0, 0.001_349_898_031_630),
            (-3.5, 0.000_232_629_079_035_525),
            (4.0, 0.999_968_328_758_167),
            (-6.0, 9.865_876_450_377e-10),
        ];
        for (z, p) in cases {
            let got = normal_cdf(z);
            assert!(
                (got - p).abs() < 1e-13 + 1e-10 * p,
                "Phi({z}) = {got}, want {p}"
            );
        }
    }
}
