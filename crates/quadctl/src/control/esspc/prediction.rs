//! Prediction matrices of (S15): X̂ = F x(k) + G Ũ over N2 samples with Nu ≤ N2 free moves, the
//! input held at its last value beyond Nu.
//!
//! F = [A; A²; …; A^N2]. Block row j (1…N2), block column i (0…Nu−1):
//! G_(j,i) = A^(j−1−i) B for i ≤ j − 1, 0 for i > j − 1 (the future cannot act on the past),
//! except in the last column, where the held input acts on every step from Nu − 1 to j − 1:
//! G_(j,Nu−1) = Σ_{l=Nu−1}^{j−1} A^(j−1−l) B (for j ≤ Nu this is the first rule again).

use nalgebra::DMatrix;

/// F (n·N2 × n) and G (n·N2 × m·Nu) for x(k+1) = A x(k) + B u(k), A n×n, B n×m.
pub fn prediction_matrices(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    horizon: usize,
    control_horizon: usize,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    // powers[p] = A^p, p = 0 … N2.
    let mut powers = Vec::with_capacity(horizon + 1);
    powers.push(DMatrix::<f64>::identity(n, n));
    for p in 1..=horizon {
        let next = &powers[p - 1] * a;
        powers.push(next);
    }
    let mut f = DMatrix::zeros(n * horizon, n);
    let mut g = DMatrix::zeros(n * horizon, m * control_horizon);
    for j in 1..=horizon {
        f.view_mut(((j - 1) * n, 0), (n, n)).copy_from(&powers[j]);
        for i in 0..control_horizon {
            let block = if i + 1 == control_horizon {
                // Σ_{l=Nu−1}^{j−1} A^(j−1−l) B (empty when j − 1 < Nu − 1).
                let mut sum = DMatrix::zeros(n, m);
                for l in i..j {
                    sum += &powers[j - 1 - l] * b;
                }
                sum
            } else if i < j {
                &powers[j - 1 - i] * b
            } else {
                continue;
            };
            g.view_mut(((j - 1) * n, i * m), (n, m)).copy_from(&block);
        }
    }
    (f, g)
}
